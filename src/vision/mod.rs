//! Cameras, the stereo rig, triangulation and pose estimation.
