//! Physical constants of the world and the agent (Habitat ObjectNav v1 values where they exist).

/// Grid cell size of every floor raster and of the navigation grid, metres.
pub const CELL: f32 = 0.05;
/// Floor slab thickness, metres.
pub const SLAB: f32 = 0.2;
/// Wall thickness in cells (0.1 m).
pub const WALL_CELLS: i32 = 2;
/// Bottom of door lintels above the floor, metres.
pub const DOOR_HEIGHT: f32 = 2.05;
/// Agent cylinder radius and height (Habitat LoCoBot-like agent).
pub const AGENT_RADIUS: f32 = 0.18;
pub const AGENT_HEIGHT: f32 = 0.88;
/// Camera height above the surface under the agent.
pub const CAMERA_HEIGHT: f32 = mfnp_shared::camera::DEFAULT_CAMERA_HEIGHT_M;
/// Discrete action magnitudes.
pub const FORWARD_STEP: f32 = 0.25;
pub const TURN_DEG: f32 = 30.0;
pub const TILT_DEG: f32 = 30.0;
/// Habitat v1 does not clamp tilt; we clamp at +-60 deg so the camera never looks straight
/// up or down (documented deviation; the renderer still handles any pitch).
pub const MAX_PITCH_DEG: f32 = 60.0;
/// Episode rules.
pub const MAX_STEPS: usize = 500;
pub const SUCCESS_DISTANCE: f32 = 0.1;
pub const VIEW_POINT_RADIUS: f32 = 1.0;
/// Largest height change between neighbouring walkable positions (navmesh max climb).
pub const MAX_CLIMB: f32 = 0.2;
