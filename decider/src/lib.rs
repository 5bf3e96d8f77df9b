//! The MFNP policy: candidate selection, target confirmation, stair decision
