# Axis-aligned box in image pixels: top-left corner plus size.
# width <= 0 or height <= 0 means "no box".
float32 x
float32 y
float32 width
float32 height
