# One body keypoint in image pixels; confidence 0 means not visible / not detected.
float32 x
float32 y
float32 confidence
