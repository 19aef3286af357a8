//! Tool waypoints that execute a correction: the cup comes down on the object's top face,
//! takes hold of it with the vacuum, moves it by the correction's planar motion (turning it
//! about the vertical through the cup by the correction's turn), lets go and lifts.
//!
//! The paper pushes a tilted object "from a side"; in a tight grid there is no room beside an
//! object for the cup, so both the push and the pull are executed as a drag on the top face,
//! the cup facing the face (along its normal, so that it seals on a tilted face too); the
//! object falls flat when it slides off what it leans on and is let go.

use tightpack_workcell::Pose;
use tightpack_workcell::nalgebra::{Rotation3, Translation3, Unit, UnitQuaternion, Vector3};

use crate::Correction;

/// The tool poses of one correction, `base_from_tool`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CorrectionMotion {
    /// Above the segment's centre, the cup pointing straight down.
    pub above: Pose,
    /// Above the segment's centre along its normal, the cup facing the face.
    pub approach: Pose,
    /// The guarded descent's aim, `press_depth` below the observed top face.
    pub contact: Pose,
    /// The end of the drag, planned from the observed contact.
    pub drag_end: Pose,
    /// Straight up from the drag's end, after the release.
    pub retreat: Pose,
    /// The drag, base frame.
    pub motion: Vector3<f64>,
    /// The turn about the vertical through the cup during the drag, radians.
    pub turn: f64,
}

impl CorrectionMotion {
    /// The motion for `correction` with the tool's x near the direction `yaw`. The cup turns
    /// toward the face normal only as far as the seal needs: it stays within
    /// `0.7 × seal_angle` of the normal (the cup's angle tolerance), so that small tilts are
    /// dragged top-down and large ones with the least wrist turn.
    pub fn new(
        correction: &Correction,
        yaw: f64,
        seal_angle: f64,
        approach_height: f64,
        press_depth: f64,
        retreat_height: f64,
    ) -> CorrectionMotion {
        let c = correction.centre.coords;
        let face = correction
            .normal
            .try_normalize(1e-12)
            .unwrap_or(Vector3::z());
        let tilt = face.z.clamp(-1.0, 1.0).acos();
        let keep = (tilt - 0.7 * seal_angle.max(0.0)).max(0.0);
        let n = match Vector3::z().cross(&face).try_normalize(1e-9) {
            Some(axis) if keep > 0.0 => {
                UnitQuaternion::from_axis_angle(&Unit::new_unchecked(axis), keep) * Vector3::z()
            }
            _ => Vector3::z(),
        };
        let rotation = facing(&n, yaw);
        let at = |offset: f64| Pose::from_parts(Translation3::from(c + n * offset), rotation);
        let contact = at(-press_depth);
        let drag_end = dragged(&contact, &correction.motion, correction.turn);
        CorrectionMotion {
            above: Pose::from_parts(
                Translation3::from(c + Vector3::z() * approach_height),
                facing(&Vector3::z(), yaw),
            ),
            approach: at(approach_height),
            contact,
            drag_end,
            retreat: Translation3::new(0.0, 0.0, retreat_height) * drag_end,
            motion: correction.motion,
            turn: correction.turn,
        }
    }

    /// The drag's end from where the cup really met the object.
    pub fn drag_from(&self, actual_contact: &Pose) -> Pose {
        dragged(actual_contact, &self.motion, self.turn)
    }

    /// The retreat from where the drag really ended.
    pub fn retreat_from(&self, actual: &Pose) -> Pose {
        let lift = self.retreat.translation.vector.z - self.drag_end.translation.vector.z;
        Translation3::new(0.0, 0.0, lift) * actual
    }
}

/// `tool` moved by `motion` and turned by `turn` about the vertical through itself.
fn dragged(tool: &Pose, motion: &Vector3<f64>, turn: f64) -> Pose {
    Pose::from_parts(
        Translation3::from(tool.translation.vector + motion),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), turn) * tool.rotation,
    )
}

/// A tool orientation with z along `-normal` and x as near as possible to the direction `yaw`.
fn facing(normal: &Vector3<f64>, yaw: f64) -> UnitQuaternion<f64> {
    let z = -normal;
    let wanted = Vector3::new(yaw.cos(), yaw.sin(), 0.0);
    let x = (wanted - z * wanted.dot(&z))
        .try_normalize(1e-9)
        .unwrap_or_else(|| z.cross(&Vector3::z()).normalize());
    let y = z.cross(&x);
    UnitQuaternion::from_rotation_matrix(&Rotation3::from_basis_unchecked(&[x, y, z]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::CorrectionKind;
    use tightpack_workcell::nalgebra::Point3;

    #[test]
    fn approach_contact_drag_retreat() {
        let correction = Correction {
            kind: CorrectionKind::Pull,
            segment: 3,
            target: 8,
            centre: Point3::new(0.5, 0.1, 0.03),
            motion: Vector3::new(-0.008, -0.006, 0.0),
            turn: 0.0,
            tilt: 0.0,
            normal: Vector3::z(),
            beta: 0.01,
        };
        let m = CorrectionMotion::new(&correction, 0.0, 0.2, 0.05, 0.004, 0.08);
        assert!((m.approach.translation.vector - Vector3::new(0.5, 0.1, 0.08)).norm() < 1e-12);
        assert!((m.contact.translation.vector - Vector3::new(0.5, 0.1, 0.026)).norm() < 1e-12);
        assert!((m.drag_end.translation.vector - Vector3::new(0.492, 0.094, 0.026)).norm() < 1e-12);
        assert!((m.retreat.translation.vector.z - 0.106).abs() < 1e-12);
        // The cup points down throughout.
        for p in [m.approach, m.contact, m.drag_end, m.retreat] {
            assert!((p.rotation * Vector3::z() + Vector3::z()).norm() < 1e-12);
        }
        // A face tilted by 20° with a 12° seal tolerance: the cup tilts by 20° − 8.4° toward it.
        let tilted = Correction {
            normal: UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 20f64.to_radians())
                * Vector3::z(),
            ..correction
        };
        let t = CorrectionMotion::new(&tilted, 0.0, 12f64.to_radians(), 0.05, 0.004, 0.08);
        let cup = -(t.contact.rotation * Vector3::z());
        assert!((cup.z.acos() - (20.0 - 8.4f64).to_radians()).abs() < 1e-9);
        assert!(cup.x > 0.0);
        // Contact met 2 mm higher: the drag keeps that height.
        let actual = Translation3::new(0.0, 0.0, 0.002) * m.contact;
        assert!((m.drag_from(&actual).translation.vector.z - 0.028).abs() < 1e-12);
    }

    #[test]
    fn a_turning_pull_turns_the_tool_about_the_vertical_through_the_cup() {
        let correction = Correction {
            kind: CorrectionKind::Pull,
            segment: 1,
            target: 2,
            centre: Point3::new(0.5, 0.1, 0.03),
            motion: Vector3::new(0.004, 0.0, 0.0),
            turn: -10f64.to_radians(),
            tilt: 0.0,
            normal: Vector3::z(),
            beta: 0.012,
        };
        let m = CorrectionMotion::new(&correction, 0.3, 0.2, 0.05, 0.004, 0.08);
        let end = m.drag_end;
        assert!((end.translation.vector - Vector3::new(0.504, 0.1, 0.026)).norm() < 1e-12);
        // Still pointing down, turned by -10° about z from the contact.
        assert!((end.rotation * Vector3::z() + Vector3::z()).norm() < 1e-12);
        let turned = m.contact.rotation.inverse() * end.rotation;
        assert!((turned.angle() - 10f64.to_radians()).abs() < 1e-9);
        assert!(
            (m.contact.rotation * (turned * Vector3::x())).y
                < (m.contact.rotation * Vector3::x()).y
        );
        // Re-planned from where the cup really met the face, the turn is the same.
        let actual = Translation3::new(0.001, 0.0, 0.002) * m.contact;
        let again = m.drag_from(&actual);
        assert!((again.rotation.angle_to(&end.rotation)).abs() < 1e-12);
    }
}
