//! The port types of the sensing nodes: workcell types carried through the blackboard, and the
//! literal forms of face classes and sensing modes.

use tightpack_bt::PortType;
use tightpack_workcell::{FaceAxis, ObjectEstimate, PickPoint, TopFaceSegment};

use crate::Exclusions;

/// `Vec<ObjectEstimate>`: the objects one sensing saw.
pub fn objects_type() -> PortType {
    PortType::opaque::<Vec<ObjectEstimate>>("Vec<ObjectEstimate>")
}

/// `ObjectEstimate`: one object.
pub fn object_type() -> PortType {
    PortType::opaque::<ObjectEstimate>("ObjectEstimate")
}

/// `Exclusions`: the objects selection passes over.
pub fn exclusions_type() -> PortType {
    PortType::opaque::<Exclusions>("Exclusions")
}

/// `PickPoint`: where the cup goes.
pub fn pick_point_type() -> PortType {
    PortType::opaque::<PickPoint>("PickPoint")
}

/// `Vec<TopFaceSegment>`: the top faces in a bin.
pub fn top_faces_type() -> PortType {
    PortType::opaque::<Vec<TopFaceSegment>>("Vec<TopFaceSegment>")
}

/// Parses a face class: `x`, `y` or `z`.
pub fn parse_face_axis(text: &str) -> Result<FaceAxis, String> {
    match text.trim() {
        "x" | "X" => Ok(FaceAxis::X),
        "y" | "Y" => Ok(FaceAxis::Y),
        "z" | "Z" => Ok(FaceAxis::Z),
        other => Err(format!(
            "expected a face class `x`, `y` or `z`, found `{other}`"
        )),
    }
}

/// Where a sensing node takes its poses from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SensingMode {
    /// From the camera's frame (segmentation and pose estimation).
    Camera,
    /// From the simulator's ground truth, perturbed at the `noise` level (the paper's ablations).
    Oracle,
}

/// Parses a sensing mode: `camera` or `oracle`.
pub fn parse_mode(text: &str) -> Result<SensingMode, String> {
    match text.trim() {
        "camera" => Ok(SensingMode::Camera),
        "oracle" => Ok(SensingMode::Oracle),
        other => Err(format!(
            "expected a sensing mode `camera` or `oracle`, found `{other}`"
        )),
    }
}

/// Checks a mode literal at load time.
pub fn check_mode(text: &str) -> Result<(), String> {
    parse_mode(text).map(|_| ())
}

/// Checks a face-class literal at load time.
pub fn check_face_axis(text: &str) -> Result<(), String> {
    parse_face_axis(text).map(|_| ())
}
