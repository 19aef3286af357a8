//! Letting go of the held object where the arm is: the last resort when the object cannot be
//! carried anywhere (the drop pose above the pile and the transit there both refused, as from
//! a hold on a side face with the wrist near a joint limit), so that it falls back into the bin
//! under it instead of being carried home on the cup.
//!
//! The release is allowed only over the bin, with the held object's centre inside the bin's
//! walls by an inset (a bar hanging from the cup may tip as it falls), and from a bounded
//! height above the bin's floor (a bar dropped from high bounces farther).

use tightpack_workcell::Pose;
use tightpack_workcell::motion_sequence::MotionStep;
use tightpack_workcell::scene::Bin;

use crate::{StepSpeeds, retreat_step};

/// Why the object may not be let go where it is.
#[derive(Debug, Clone, PartialEq)]
pub enum InPlaceRefusal {
    /// The held object's centre is not over the bin's floor (inside the walls by the inset).
    NotOverBin {
        /// The bin.
        bin: String,
        /// The centre's x in the bin's frame, metres.
        x: f64,
        /// The centre's y in the bin's frame, metres.
        y: f64,
        /// The inset required, metres.
        inset: f64,
    },
    /// The held object's centre is higher above the bin's floor than a drop may start.
    TooHigh {
        /// The bin.
        bin: String,
        /// The centre's height above the floor, metres.
        height: f64,
        /// The highest allowed, metres.
        max_height: f64,
    },
}

impl std::fmt::Display for InPlaceRefusal {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            InPlaceRefusal::NotOverBin { bin, x, y, inset } => write!(
                f,
                "the held object's centre ({x:.3}, {y:.3}) m in bin `{bin}`'s frame is not over \
                 its floor (inside the walls by {inset:.3} m)"
            ),
            InPlaceRefusal::TooHigh {
                bin,
                height,
                max_height,
            } => write!(
                f,
                "the held object's centre is {height:.3} m above bin `{bin}`'s floor, higher \
                 than {max_height:.3} m"
            ),
        }
    }
}

impl std::error::Error for InPlaceRefusal {}

impl InPlaceRefusal {
    /// The `reason` a node reports: `not_over_bin` or `too_high`.
    pub fn kind(&self) -> &'static str {
        match self {
            InPlaceRefusal::NotOverBin { .. } => "not_over_bin",
            InPlaceRefusal::TooHigh { .. } => "too_high",
        }
    }
}

/// Checks that the object held at `object_from_tool` (the tool's pose in the object's frame;
/// identity: judge the cup itself) by the tool at `tool` hangs over `bin`'s floor, `inset`
/// inside its walls, at most `max_height` above the floor; returns that height.
pub fn check_release_in_place(
    bin: &Bin,
    tool: &Pose,
    object_from_tool: &Pose,
    inset: f64,
    max_height: f64,
) -> Result<f64, InPlaceRefusal> {
    let object = tool * object_from_tool.inverse();
    let centre = bin
        .base_from_bin
        .inverse_transform_point(&object.translation.vector.into());
    let half = bin.inner_size / 2.0;
    if centre.x.abs() > half.x - inset || centre.y.abs() > half.y - inset || centre.z < 0.0 {
        return Err(InPlaceRefusal::NotOverBin {
            bin: bin.name.clone(),
            x: centre.x,
            y: centre.y,
            inset,
        });
    }
    if centre.z > max_height {
        return Err(InPlaceRefusal::TooHigh {
            bin: bin.name.clone(),
            height: centre.z,
            max_height,
        });
    }
    Ok(centre.z)
}

/// Vacuum off where the tool is, time for the object to fall and settle, the check that it
/// left the cup, and a retreat straight up (which, if refused, leaves the object released).
pub fn release_in_place_steps(retreat_height: f64, speeds: &StepSpeeds) -> Vec<MotionStep> {
    vec![
        MotionStep::ExpectAttached(true),
        MotionStep::Vacuum(false),
        MotionStep::Dwell(2.0 * speeds.settle),
        MotionStep::ExpectAttached(false),
        retreat_step(retreat_height, speeds),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use tightpack_workcell::nalgebra::{UnitQuaternion, Vector3};
    use tightpack_workcell::scene::Scene;

    fn source_bin() -> Bin {
        let scene = Scene::default_embedded();
        scene
            .bin(&scene.source_bin)
            .expect("the default scene's source bin")
            .clone()
    }

    /// A tool pose `(x, y)` from the bin's centre (bin frame) and `z` above its floor.
    fn tool_at(bin: &Bin, x: f64, y: f64, z: f64) -> Pose {
        let p = bin.base_from_bin * tightpack_workcell::nalgebra::Point3::new(x, y, z);
        Pose::from_parts(p.coords.into(), UnitQuaternion::identity())
    }

    #[test]
    fn over_the_floor_and_low_enough_the_object_may_be_let_go() {
        let bin = source_bin();
        let tool = tool_at(&bin, 0.05, -0.1, 0.2);
        let height = check_release_in_place(&bin, &tool, &Pose::identity(), 0.02, 0.3)
            .expect("over the floor");
        assert!((height - 0.2).abs() < 1e-9, "{height}");
    }

    #[test]
    fn beyond_the_inset_or_above_the_height_it_is_refused_with_the_reason() {
        let bin = source_bin();
        // The bin is 0.24 m wide along x: 0.11 from its centre is 1 cm from the wall.
        let near_wall = tool_at(&bin, 0.11, 0.05, 0.1);
        let refusal = check_release_in_place(&bin, &near_wall, &Pose::identity(), 0.02, 0.3)
            .expect_err("too near the wall");
        assert_eq!(refusal.kind(), "not_over_bin");
        assert_eq!(
            refusal.to_string(),
            "the held object's centre (0.110, 0.050) m in bin `source`'s frame is not over its \
             floor (inside the walls by 0.020 m)"
        );
        let high = tool_at(&bin, 0.0, 0.0, 0.45);
        let refusal = check_release_in_place(&bin, &high, &Pose::identity(), 0.02, 0.3)
            .expect_err("too high");
        assert_eq!(refusal.kind(), "too_high");
        assert_eq!(
            refusal.to_string(),
            "the held object's centre is 0.450 m above bin `source`'s floor, higher than 0.300 m"
        );
    }

    #[test]
    fn the_held_objects_centre_is_judged_not_the_cups() {
        let bin = source_bin();
        // The cup 1 cm inside the inset, the object hanging 4 cm farther out (a side hold).
        let tool = tool_at(&bin, 0.09, 0.0, 0.2);
        let in_bin = Vector3::new(0.04, 0.0, 0.0);
        let outwards = bin.base_from_bin.rotation * in_bin;
        // object_from_tool: the tool's pose in the object's frame (tool = object · it).
        let object_from_tool = Pose::from_parts((-outwards).into(), UnitQuaternion::identity());
        assert!(check_release_in_place(&bin, &tool, &Pose::identity(), 0.02, 0.3).is_ok());
        assert_eq!(
            check_release_in_place(&bin, &tool, &object_from_tool, 0.02, 0.3)
                .expect_err("the object hangs over the wall")
                .kind(),
            "not_over_bin"
        );
    }

    #[test]
    fn the_steps_let_go_where_the_tool_is_and_check_the_object_left() {
        let steps = release_in_place_steps(0.1, &StepSpeeds::default());
        let names: Vec<String> = steps.iter().map(|s| format!("{s:?}")).collect();
        assert_eq!(
            names[..4],
            [
                "ExpectAttached(true)",
                "Vacuum(false)",
                "Dwell(0.5)",
                "ExpectAttached(false)"
            ]
        );
        assert_eq!(steps.len(), 5);
    }
}
