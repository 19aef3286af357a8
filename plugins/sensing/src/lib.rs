//! tightpack plugin `sensing`: the paper's perception stage ("Baseline: Sense, Pick and
//! Transfer") on real RGB-D frames, simulated or from a camera, never on ground truth (except
//! in the explicit noisy-oracle mode).
//!
//! # Pipeline
//! 0. The frame, as the nodes read it (`Workcell::capture_filtered`): the camera's capture
//!    with its mixed ("flying") pixels removed by the workcell's
//!    [`MixedPixelFilter`](tightpack_workcell::MixedPixelFilter) (a depth between the two
//!    sides of a depth edge, more than three σ of the camera's noise from each: a point in
//!    mid-air beside an object's edge). The filter lives in the workcell, below every
//!    plugin, because the pick points, the toppling planes and the push's obstacle clouds
//!    read the same frames; the functions below take whatever frame they are given.
//! 1. [`prepare_cloud`]: depth to an [`OrganisedCloud`] in the base frame, cropped to the bin,
//!    floor and walls removed, normals from integral images ([`estimate_organised_normals`]).
//! 2. [`InstanceSegmenter`]: object instances; the built-in [`RegionGrowingSegmenter`] grows
//!    planar facets ([`grow_facets`]) and joins the faces of one box; coplanar boxes that touch
//!    are split by the model's face sizes ([`MergedSegmentSplit`]). [`ObjectSensing`] drops
//!    segments with too few pixels or too low a confidence (the paper's filters).
//! 3. [`CuboidPoseEstimator`]: each segment's 6D pose from its visible faces and the model's
//!    size ([`fit_face_rectangle`]), refined by [`PointToPlaneIcp`], with a confidence and
//!    the up face.
//! 4. [`select_object`]: by descending mean Z, the first object whose up face allows the target
//!    placement by a top-down pick, else the highest, to be toppled ([`SelectionCase`]).
//! 5. [`PickPointSearch`]: the pick point (model face score, then a local search for the
//!    largest flat disc under the cup).
//! 6. [`GraspFaceCheck`]: after a pick, the face the cup holds, and whether it is the wrong one.
//! 7. [`TopFaceSegmentation`]: one top face per object in the target bin, for fine correction.
//! 8. [`NoisyOracle`]: perturbed ground truth, the paper's simulated ablation mode.
//!
//! The [`nodes`] (`SenseObjects`, `SelectObject`, `ComputePickPoint`, `CheckGraspFace`,
//! `SenseTopFaces`) wrap these for behavior trees. The algorithms are plain functions over
//! workcell types: they run without a tree and without a simulator. [`render_box_scene`] draws
//! exact depth frames of boxes for this crate's tests and benchmark.
#![deny(missing_docs)]

mod box_scene_render;
mod cloud_preparation;
mod cuboid_pose;
mod face_rectangle;
mod facet_adjacency;
mod facet_growing;
mod facet_labels;
mod grasp_face_check;
mod instance_mask_segmenter;
mod instance_segmenter;
mod merged_segment_split;
pub mod nodes;
mod noisy_oracle;
mod object_selection;
mod object_sensing;
mod organised_cloud;
mod organised_normals;
mod pick_point;
mod pick_point_raster;
mod point_to_plane_icp;
mod region_growing_segmenter;
mod segment_overlay;
mod sensing_error;
#[cfg(test)]
mod test_scene;
mod top_face_segments;
mod zeroed_buffers;

pub use box_scene_render::{RenderBox, render_box_scene};
pub use cloud_preparation::{CloudPreparation, organise_frame, prepare_cloud};
pub use cuboid_pose::{CuboidFit, CuboidPoseEstimator};
pub use face_rectangle::{FaceRectangle, RECTANGLE_SIDES, fit_face_rectangle};
pub use facet_adjacency::facet_adjacency;
pub use facet_growing::{Facet, FacetGrowing, grow_facets, grow_facets_in};
pub use grasp_face_check::{GraspFaceCheck, GraspFaceReport};
pub use instance_mask_segmenter::InstanceMaskSegmenter;
pub use instance_segmenter::{InstanceSegment, InstanceSegmenter};
pub use merged_segment_split::MergedSegmentSplit;
pub use noisy_oracle::NoisyOracle;
pub use object_selection::{
    Exclusions, Selection, SelectionCase, allows_top_down_pick, neighbour_points, order_by_height,
    select_object, select_object_where,
};
pub use object_sensing::{ObjectSensing, SensedObjects, add_up_face_points};
pub use organised_cloud::OrganisedCloud;
pub use organised_normals::{NormalEstimation, estimate_organised_normals};
pub use pick_point::{PickPointSearch, face_pick_score};
pub use point_to_plane_icp::{IcpResult, PointToPlaneIcp, closest_on_box};
pub use region_growing_segmenter::RegionGrowingSegmenter;
pub use segment_overlay::segment_overlay;
pub use sensing_error::SensingError;
pub use tightpack_workcell::PlaneFit;
pub use top_face_segments::TopFaceSegmentation;

use tightpack_bt::Registry;

/// Registers this plugin's node types: `SenseObjects`, `SelectObject`, `ComputePickPoint`,
/// `CheckGraspFace` and `SenseTopFaces`.
pub fn register(registry: &mut Registry) {
    registry.register_sync_action::<nodes::SenseObjects>();
    registry.register_sync_action::<nodes::SelectObject>();
    registry.register_sync_action::<nodes::ExcludeObject>();
    registry.register_sync_action::<nodes::ClearExclusions>();
    registry.register_sync_action::<nodes::ComputePickPoint>();
    registry.register_sync_action::<nodes::CheckGraspFace>();
    registry.register_sync_action::<nodes::SenseTopFaces>();
}
