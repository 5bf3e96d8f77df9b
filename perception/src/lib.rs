//! Frame sources, segmentation backends and stair detection
