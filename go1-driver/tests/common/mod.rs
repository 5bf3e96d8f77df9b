pub mod reference_vectors;
