//! The mfnp launcher: runs and supervises the process graph, runs evaluations
