//! Fast marching, frontier candidates, local policy and the real-time control loop
