//! The per-floor semantic map: projection of RGB-D frames into the map tensor
