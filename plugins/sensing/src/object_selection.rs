//! Step 4 of sensing: which object to pick next (the paper's baseline selection).
//!
//! Segments are taken by descending mean Z (the highest first). The first whose up face lets
//! it reach the target placement by a top-down pick is chosen: a top-down pick holds the object
//! by its up face and puts it down on the opposite face, which is of the same face class, so the
//! up face's axis must equal the target face axis. If none qualifies, the highest object is
//! chosen to be toppled.
//!
//! [`select_object_where`] adds the paper's other condition on "allows a top-down pick": only
//! top-down picks within an alignment threshold, and a place on the face where the cup seals
//! (the experiments: "Only top-down grasps are allowed within a given alignment threshold").
//! An object that fails it (leaning steeply on a neighbour, its face covered) is passed over
//! for the next one, as one without the target face is; the object to topple is the highest
//! that can be picked at all.

use tightpack_workcell::nalgebra::{Point3, Vector3};
use tightpack_workcell::scene::SuctionSpec;
use tightpack_workcell::{CuboidModel, FaceAxis, ObjectEstimate};

use crate::PickPointSearch;

/// Objects the tree has given up on for now: the centres of objects whose pick or topple
/// failed (unreachable, no seal, blocked descent). On a real workcell as in a deterministic
/// simulation, sensing the unchanged pile again chooses the same object and fails the same
/// way; a bin-picking system keeps such a list so that the next attempt tries the next object.
/// An object counts as excluded while its sensed centre lies within `radius` of an entry (it
/// may shift a little when a neighbour is taken away).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Exclusions {
    /// The centres of the excluded objects, base frame, metres.
    pub centres: Vec<Point3<f64>>,
}

impl Exclusions {
    /// How close a sensed centre must be to an entry to count as the same object, metres.
    pub const DEFAULT_RADIUS: f64 = 0.02;

    /// Whether `estimate` is one of the excluded objects.
    pub fn excludes(&self, estimate: &ObjectEstimate, radius: f64) -> bool {
        let centre = Point3::from(estimate.base_from_object.translation.vector);
        self.centres.iter().any(|c| (c - centre).norm() <= radius)
    }

    /// Adds `estimate`'s centre.
    pub fn exclude(&mut self, estimate: &ObjectEstimate) {
        self.centres
            .push(Point3::from(estimate.base_from_object.translation.vector));
    }
}

/// Why the chosen object was chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SelectionCase {
    /// Its up face allows the target placement by a top-down pick.
    TopDownPick,
    /// No object shows the needed face: the highest one is to be toppled.
    Topple,
}

impl SelectionCase {
    /// The name written to ports and output: `pick` or `topple`.
    pub fn name(self) -> &'static str {
        match self {
            SelectionCase::TopDownPick => "pick",
            SelectionCase::Topple => "topple",
        }
    }
}

/// The outcome of object selection.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Selection {
    /// Index of the chosen estimate in the list given to [`select_object`].
    pub index: usize,
    /// Why it was chosen.
    pub case: SelectionCase,
}

/// Indices of `estimates` by descending mean Z (ties by ascending segment id, for determinism).
pub fn order_by_height(estimates: &[ObjectEstimate]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..estimates.len()).collect();
    order.sort_by(|&a, &b| {
        estimates[b]
            .mean_z
            .total_cmp(&estimates[a].mean_z)
            .then(estimates[a].segment.cmp(&estimates[b].segment))
    });
    order
}

/// Whether `estimate` allows a top-down pick with the cup `suction`: its up face's normal within
/// the cup's `angle_tolerance` of vertical (the paper's alignment threshold; past it the cup,
/// coming down along the normal, slants its tube into the neighbours the object leans on), and
/// a pick point ([`PickPointSearch`]) with a flat disc the size of the cup on that face.
///
/// `neighbours` are the points of the other objects: the suction tool must clear those that
/// stand above the face ([`PickPointSearch::pick_point_clear_of`]).
pub fn allows_top_down_pick(
    estimate: &ObjectEstimate,
    model: &CuboidModel,
    suction: &SuctionSpec,
    neighbours: &[Point3<f64>],
) -> bool {
    let up = estimate.base_from_object.rotation * estimate.up_face.normal();
    let tilt = up.dot(&Vector3::z()).clamp(-1.0, 1.0).acos();
    tilt <= suction.angle_tolerance
        && PickPointSearch::default()
            .pick_point_clear_of(estimate, model, suction, neighbours)
            .is_ok()
}

/// The points of every estimate in `objects` but `estimate` (by segment): the neighbours the
/// suction tool must clear when it picks `estimate`.
pub fn neighbour_points(estimate: &ObjectEstimate, objects: &[ObjectEstimate]) -> Vec<Point3<f64>> {
    objects
        .iter()
        .filter(|o| o.segment != estimate.segment)
        .flat_map(|o| o.cloud.points.iter().copied())
        .collect()
}

/// Chooses the object to pick for a placement on face class `target_face` (see the module docs).
/// Only estimates of `model` are considered; `None` when there is none.
pub fn select_object(
    estimates: &[ObjectEstimate],
    model: &str,
    target_face: FaceAxis,
) -> Option<Selection> {
    select_object_where(estimates, model, target_face, |_| true)
}

/// [`select_object`] among the objects for which `top_down_pickable` holds (the alignment
/// threshold and a pick point, see the module docs): the highest pickable one with the target
/// face up; else the highest pickable one, to be toppled; else (nothing pickable) the highest.
pub fn select_object_where(
    estimates: &[ObjectEstimate],
    model: &str,
    target_face: FaceAxis,
    top_down_pickable: impl Fn(&ObjectEstimate) -> bool,
) -> Option<Selection> {
    let order: Vec<usize> = order_by_height(estimates)
        .into_iter()
        .filter(|&i| estimates[i].model == model)
        .collect();
    let highest = *order.first()?;
    let pickable: Vec<usize> = order
        .iter()
        .copied()
        .filter(|&i| top_down_pickable(&estimates[i]))
        .collect();
    Some(
        pickable
            .iter()
            .find(|&&i| estimates[i].up_face.axis == target_face)
            .map(|&index| Selection {
                index,
                case: SelectionCase::TopDownPick,
            })
            .unwrap_or(Selection {
                index: pickable.first().copied().unwrap_or(highest),
                case: SelectionCase::Topple,
            }),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use tightpack_workcell::{Face, PointCloud, Pose};

    fn estimate(segment: u32, mean_z: f64, up: FaceAxis) -> ObjectEstimate {
        ObjectEstimate {
            model: "soap".into(),
            segment,
            base_from_object: Pose::identity(),
            up_face: Face {
                axis: up,
                positive: true,
            },
            confidence: 1.0,
            mean_z,
            pixel_count: 1000,
            cloud: PointCloud::default(),
        }
    }

    #[test]
    fn the_highest_object_with_the_right_face_is_picked() {
        let e = vec![
            estimate(0, 0.05, FaceAxis::Z),
            estimate(1, 0.09, FaceAxis::Y),
            estimate(2, 0.07, FaceAxis::Z),
        ];
        assert_eq!(order_by_height(&e), vec![1, 2, 0]);
        let s = select_object(&e, "soap", FaceAxis::Z).expect("a selection");
        assert_eq!(
            s,
            Selection {
                index: 2,
                case: SelectionCase::TopDownPick
            }
        );
    }

    #[test]
    fn without_the_right_face_the_highest_is_toppled() {
        let e = vec![
            estimate(0, 0.05, FaceAxis::Y),
            estimate(1, 0.09, FaceAxis::X),
        ];
        let s = select_object(&e, "soap", FaceAxis::Z).expect("a selection");
        assert_eq!(
            s,
            Selection {
                index: 1,
                case: SelectionCase::Topple
            }
        );
        assert_eq!(s.case.name(), "topple");
        assert!(select_object(&e, "toothpaste", FaceAxis::Z).is_none());
    }

    /// The regression behind picks that failed again and again on one object: the highest
    /// object with the target face up leant 40 degrees on a neighbour (or had no flat patch
    /// for the cup) and was chosen on every attempt; the next one down is chosen instead.
    #[test]
    fn an_object_that_allows_no_top_down_pick_is_passed_over() {
        let e = vec![
            estimate(0, 0.05, FaceAxis::Z),
            estimate(1, 0.09, FaceAxis::Z),
            estimate(2, 0.07, FaceAxis::Y),
        ];
        let s = select_object_where(&e, "soap", FaceAxis::Z, |o| o.segment != 1);
        assert_eq!(
            s,
            Some(Selection {
                index: 0,
                case: SelectionCase::TopDownPick
            })
        );
        // No pickable object shows the target face: the highest pickable one is toppled.
        let s = select_object_where(&e, "soap", FaceAxis::Z, |o| o.segment == 2);
        assert_eq!(
            s,
            Some(Selection {
                index: 2,
                case: SelectionCase::Topple
            })
        );
        // Nothing pickable at all: the highest, as without the condition.
        let s = select_object_where(&e, "soap", FaceAxis::Z, |_| false);
        assert_eq!(s.map(|s| s.index), Some(1));
    }

    /// A soap lying flat allows a top-down pick; the same estimate leaning 40 degrees (seed 1
    /// of the default scene: a bar leaning on its neighbour, picked along its normal again and
    /// again without a seal) does not.
    #[test]
    fn a_steeply_leaning_face_allows_no_top_down_pick() {
        use crate::test_scene::{frame, scene, soap, source_bin};
        use crate::{ObjectSensing, RegionGrowingSegmenter};
        use tightpack_workcell::nalgebra::{Translation3, UnitQuaternion};
        let (bin, model) = (source_bin(), soap());
        let floor = bin.floor_centre();
        let flat = Pose::translation(floor.x, floor.y, floor.z + 0.015);
        let sensed = ObjectSensing::default()
            .sense(
                &frame(&bin, &[flat], true, 5),
                &bin,
                std::slice::from_ref(&model),
                &RegionGrowingSegmenter::default(),
            )
            .expect("objects");
        let e = sensed
            .estimates
            .first()
            .expect("the soap is sensed")
            .clone();
        let suction = scene().suction;
        assert!(allows_top_down_pick(&e, &model, &suction, &[]));
        // The whole object, its observed points included, tipped about its centre: the pick
        // point search alone still finds the flat patch, the alignment threshold refuses it.
        let centre = e.base_from_object.translation.vector;
        let tip = |angle: f64| {
            let motion: Pose = Translation3::from(centre)
                * UnitQuaternion::from_euler_angles(angle.to_radians(), 0.0, 0.0)
                * Translation3::from(-centre);
            let mut o = e.clone();
            o.base_from_object = motion * o.base_from_object;
            for p in &mut o.cloud.points {
                *p = motion * *p;
            }
            o
        };
        let leaning = tip(40.0);
        assert!(
            PickPointSearch::default()
                .pick_point(&leaning, &model, &suction)
                .is_ok()
        );
        assert!(!allows_top_down_pick(&leaning, &model, &suction, &[]));
        assert!(allows_top_down_pick(&tip(10.0), &model, &suction, &[]));
    }
}
