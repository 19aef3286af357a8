//! Scene descriptions: the workcell that a tree runs in (bins, objects, cameras, robot, cup).
//!
//! The types here are the validated, in-memory form. Files under `assets/` are loaded into
//! them with `FILE:LINE:COLUMN` errors.

mod bin;
mod camera_model;
mod camera_spec;
// `scene/scene.rs` holds `Scene` itself, named after its type like the other files here.
#[allow(clippy::module_inception)]
mod scene;
mod table;

pub use bin::{Bin, BinWall, WallCompliance};
pub use camera_model::CameraModel;
pub use camera_spec::{CameraSpec, DepthNoise};
pub use scene::{
    FaultInjection, ObjectSpawn, PhysicsSpec, PointLight, RobotSpec, Scene, SuctionSpec, TargetSpec,
};
pub use table::{TABLE_MARGIN, TABLE_THICKNESS, table_box};
