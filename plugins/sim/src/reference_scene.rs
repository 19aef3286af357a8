//! A simple workcell built in code: two axis-aligned bins in front of the iiwa at (0.55, ±0.30),
//! soap bars, an SR300 straight above each bin.
//!
//! Tests and benchmarks that need round numbers use it (bin walls at known coordinates, a
//! camera looking straight down); the paper's workcell as the project ships it is
//! `assets/scenes/default.yaml` (`Scene::default_embedded()`), with yawed bins inside the arm's
//! 40-70 cm reach annulus. Note that the far walls of these bins lie at 0.7 m, at the edge of
//! top-down reach.

use std::f64::consts::PI;
use std::path::PathBuf;

use nalgebra::{Point3, Vector3};
use tightpack_workcell::pose::pose_from_position_rpy;
use tightpack_workcell::scene::{
    Bin, CameraSpec, DepthNoise, FaultInjection, ObjectSpawn, PhysicsSpec, PointLight, RobotSpec,
    Scene, SuctionSpec, TargetSpec, WallCompliance,
};
use tightpack_workcell::{CameraIntrinsics, CuboidModel, FaceAxis, Pose};

/// The workcell's URDF in this checkout (an absolute path, so tests run from any directory).
pub const IIWA14_URDF_PATH: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../assets/robots/iiwa14.urdf"
);

/// A soap bar like the paper's: 9 × 6 × 3 cm, 110 g.
pub fn soap_bar() -> CuboidModel {
    CuboidModel {
        name: "soap".into(),
        size: Vector3::new(0.09, 0.06, 0.03),
        mass: 0.11,
        friction: 0.5,
        colour: [220, 190, 150],
        stable_faces: vec![FaceAxis::Z, FaceAxis::Y, FaceAxis::X],
    }
}

/// An open bin of the reference workcell at `(x, y)` on the table.
pub fn reference_bin(name: &str, x: f64, y: f64, inner_size: Vector3<f64>) -> Bin {
    Bin::new(
        name,
        pose_from_position_rpy([x, y, 0.005], [0.0, 0.0, 0.0]),
        inner_size,
        0.005,
        WallCompliance::new(2000.0, 20.0, 0.008),
    )
}

/// An SR300 looking straight down into a bin from `height` above its floor.
pub fn overhead_sr300(name: &str, bin: &Bin, height: f64) -> CameraSpec {
    let floor = bin.floor_centre();
    // OpenCV camera axes: z out of the lens (down), x along the world x, y along world -y.
    let base_from_camera: Pose =
        pose_from_position_rpy([floor.x, floor.y, floor.z + height], [PI, 0.0, 0.0]);
    CameraSpec {
        name: name.into(),
        model: "sr300".into(),
        bin: bin.name.clone(),
        intrinsics: CameraIntrinsics {
            width: 640,
            height: 480,
            fx: 475.0,
            fy: 475.0,
            cx: 319.5,
            cy: 239.5,
        },
        base_from_camera,
        min_depth: 0.2,
        max_depth: 1.5,
        noise: DepthNoise {
            axial_base: 0.0005,
            axial_quadratic: 0.0015,
            edge_dropout: 0.3,
            edge_threshold: 0.01,
            random_dropout: 0.002,
            depth_unit: 0.000125,
        },
    }
}

/// The reference workcell with `count` soap bars in the source bin.
pub fn reference_scene(count: usize) -> Scene {
    let source = reference_bin("source", 0.55, -0.30, Vector3::new(0.30, 0.24, 0.12));
    let target = reference_bin("target", 0.55, 0.30, Vector3::new(0.30, 0.20, 0.10));
    let cameras = vec![
        overhead_sr300("source_camera", &source, 0.65),
        overhead_sr300("target_camera", &target, 0.65),
    ];
    Scene {
        name: "reference".into(),
        source: None,
        table_height: 0.0,
        bins: vec![source, target],
        source_bin: "source".into(),
        targets: vec![TargetSpec {
            bin: "target".into(),
            model: "soap".into(),
            face: FaceAxis::Z,
            layers: 1,
            gap: 0.0,
            max_objects: None,
        }],
        objects: vec![ObjectSpawn {
            model: soap_bar(),
            count,
        }],
        cameras,
        robot: RobotSpec {
            urdf: PathBuf::from(IIWA14_URDF_PATH),
            world_from_base: Pose::identity(),
            tool_link: "suction_cup".into(),
            home: vec![0.0, 0.35, 0.0, -1.5, 0.0, 1.25, 0.0],
            cartesian_speed: 0.15,
        },
        suction: SuctionSpec {
            cup_radius: 0.01,
            angle_tolerance: 12f64.to_radians(),
            flatness_tolerance: 0.002,
            stiffness: 600.0,
            damping: 8.0,
            angular_stiffness: 3.0,
            max_force: 20.0,
        },
        light: PointLight {
            position: Point3::new(0.4, 0.0, 1.2),
            intensity: 0.8,
            ambient: 0.25,
        },
        physics: PhysicsSpec {
            timestep: 1.0 / 240.0,
            gravity: Vector3::new(0.0, 0.0, -9.81),
            bin_friction: 0.4,
        },
        faults: FaultInjection::default(),
    }
}
