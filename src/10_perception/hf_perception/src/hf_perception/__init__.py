"""Person detection, pose, pose-induced face/torso boxes, face and torso embeddings (ROS-free core + one node per camera)."""
