# All persons seen in one camera frame.
# header.stamp = stamp of the source image; header.frame_id = camera optical frame.
Header header
string camera                  # "fisheye" or "rgbd"
uint32 image_width
uint32 image_height
bool embeddings_computed       # true when face/torso embeddings were computed for this frame
Person[] persons
