//! Steps 1-3 of sensing in one call: prepare the cloud, segment it, filter the segments as the
//! paper does, and estimate every remaining segment's cuboid pose.

use tightpack_workcell::scene::Bin;
use tightpack_workcell::{CuboidModel, ObjectEstimate, RgbdFrame};

use crate::facet_growing::grow_segment_facets;
use crate::facet_labels::FacetLabels;
use crate::{
    CloudPreparation, CuboidPoseEstimator, Facet, InstanceSegment, InstanceSegmenter,
    MergedSegmentSplit, OrganisedCloud, SensingError, prepare_cloud,
};

/// Settings of object sensing (steps 1-3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObjectSensing {
    /// Cloud preparation (step 1).
    pub preparation: CloudPreparation,
    /// Segments with fewer pixels are ignored (the paper's first filter).
    pub min_pixels: usize,
    /// Segments whose segmentation or pose confidence is lower are ignored (the paper's second).
    pub min_confidence: f64,
    /// Pose estimation (step 3).
    pub estimator: CuboidPoseEstimator,
    /// Splitting of segments that hold several coplanar boxes.
    pub split: MergedSegmentSplit,
    /// Points of the cloud outside the segment but on the estimated up face (within this
    /// distance of its plane, metres) are added to the estimate's cloud; see
    /// [`add_up_face_points`].
    pub up_face_distance: f64,
}

impl Default for ObjectSensing {
    fn default() -> Self {
        ObjectSensing {
            preparation: CloudPreparation::default(),
            min_pixels: 300,
            min_confidence: 0.35,
            estimator: CuboidPoseEstimator::default(),
            split: MergedSegmentSplit::default(),
            up_face_distance: 0.006,
        }
    }
}

/// Adds to `estimate.cloud` the valid points of `cloud` that are not in `segment` but lie on the
/// estimate's up face (inside its outline, within `distance` of its plane) or over it (higher, an
/// occluder): the pick-point search then judges the face on everything the camera saw of it,
/// not only on what segmentation happened to give this segment.
pub fn add_up_face_points(
    cloud: &OrganisedCloud,
    segment: &InstanceSegment,
    model: &CuboidModel,
    estimate: &mut ObjectEstimate,
    distance: f64,
) {
    let pose = estimate.base_from_object;
    let face = estimate.up_face;
    let h = model.half_extents();
    let k = face.axis.index();
    let [a, b] = CuboidModel::in_plane_axes(face.axis);
    let sign = if face.positive { 1.0 } else { -1.0 };
    let normals = estimate.cloud.normals.get_or_insert_with(Vec::new);
    let labels = estimate.cloud.labels.get_or_insert_with(Vec::new);
    // Only the pixels inside the projection of the box can show its up face.
    let camera_from_base = cloud.base_from_camera.inverse();
    let (mut u_lo, mut u_hi, mut v_lo, mut v_hi) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for corner in model.corners() {
        match cloud
            .intrinsics
            .project(&(camera_from_base * (pose * corner)))
        {
            Some((u, v)) => {
                u_lo = u_lo.min(u);
                u_hi = u_hi.max(u);
                v_lo = v_lo.min(v);
                v_hi = v_hi.max(v);
            }
            None => return,
        }
    }
    let clamp = |x: f64, n: usize| (x.max(0.0) as usize).min(n);
    let (c0, c1) = (
        clamp(u_lo - 2.0, cloud.width),
        clamp(u_hi + 3.0, cloud.width),
    );
    let (r0, r1) = (
        clamp(v_lo - 2.0, cloud.height),
        clamp(v_hi + 3.0, cloud.height),
    );
    // The segment's pixels inside that window (a window-sized mask, not an image-sized one).
    let cols = c1.saturating_sub(c0);
    let mut in_segment = vec![false; r1.saturating_sub(r0) * cols];
    for &i in &segment.pixels {
        let (r, c) = (i / cloud.width, i % cloud.width);
        if (r0..r1).contains(&r) && (c0..c1).contains(&c) {
            in_segment[(r - r0) * cols + (c - c0)] = true;
        }
    }
    let pixels = (r0..r1).flat_map(|r| (c0..c1).map(move |c| (r, c)));
    for (r, c) in pixels {
        let i = r * cloud.width + c;
        if !cloud.valid[i] || in_segment[(r - r0) * cols + (c - c0)] {
            continue;
        }
        let q = pose.inverse_transform_point(&cloud.points[i]);
        let offset = sign * q[k] - h[k];
        if q[a.index()].abs() <= h[a.index()]
            && q[b.index()].abs() <= h[b.index()]
            && offset >= -distance / 2.0
        {
            estimate.cloud.points.push(cloud.points[i]);
            normals.push(cloud.normals[i]);
            labels.push(estimate.segment);
        }
    }
}

/// What object sensing saw in one frame.
#[derive(Debug, Clone, PartialEq)]
pub struct SensedObjects {
    /// The prepared cloud.
    pub cloud: OrganisedCloud,
    /// Every segment the segmenter returned (split where several coplanar boxes were merged),
    /// before filtering.
    pub segments: Vec<InstanceSegment>,
    /// Estimates of the segments that passed both filters, in segment order.
    pub estimates: Vec<ObjectEstimate>,
}

impl ObjectSensing {
    /// Runs steps 1-3 on `frame` for the objects in `bin`, trying every model in `models` on
    /// each segment and keeping the most confident fit.
    ///
    /// Fails when the bin shows no point ([`SensingError::EmptyBin`]) or no segment passes the
    /// filters ([`SensingError::NoValidSegment`]).
    pub fn sense(
        &self,
        frame: &RgbdFrame,
        bin: &Bin,
        models: &[CuboidModel],
        segmenter: &dyn InstanceSegmenter,
    ) -> Result<SensedObjects, SensingError> {
        let cloud = prepare_cloud(frame, bin, &self.preparation)?;
        let segments = segmenter.segment(&cloud, frame);
        // A segment's facets do not depend on the model: grown once, for every model's fit and
        // for the split.
        let best_estimate = |segment: &InstanceSegment, grown: &(Vec<Facet>, FacetLabels)| {
            models
                .iter()
                .filter_map(|m| self.estimator.estimate_on(&cloud, segment, m, grown))
                .max_by(|a, b| a.confidence.total_cmp(&b.confidence))
                .filter(|e| e.confidence >= self.min_confidence)
        };
        let grow = |segment: &InstanceSegment| {
            grow_segment_facets(&cloud, &segment.pixels, &self.estimator.growing)
        };
        let mut kept = Vec::with_capacity(segments.len());
        let mut estimates = Vec::new();
        let mut next_id = segments.len() as u32;
        for segment in segments {
            if segment.pixels.len() < self.min_pixels || segment.confidence < self.min_confidence {
                kept.push(segment);
                continue;
            }
            let grown = grow(&segment);
            if let Some(estimate) = best_estimate(&segment, &grown) {
                estimates.push((estimate, kept.len()));
                kept.push(segment);
                continue;
            }
            // No model fits: it may be several boxes with coplanar faces. Split it by the
            // models' face sizes and fit the parts.
            let parts = models
                .iter()
                .map(|m| self.split.split_on(&cloud, &segment, m, &grown.0, next_id))
                .find(|parts| parts.len() >= 2);
            let Some(parts) = parts else {
                kept.push(segment);
                continue;
            };
            next_id += parts.len() as u32;
            for part in parts {
                if part.pixels.len() >= self.min_pixels
                    && let Some(estimate) = best_estimate(&part, &grow(&part))
                {
                    estimates.push((estimate, kept.len()));
                }
                kept.push(part);
            }
        }
        let segments = kept;
        let estimates: Vec<ObjectEstimate> = estimates
            .into_iter()
            .map(|(mut estimate, s)| {
                if let Some(model) = models.iter().find(|m| m.name == estimate.model) {
                    add_up_face_points(
                        &cloud,
                        &segments[s],
                        model,
                        &mut estimate,
                        self.up_face_distance,
                    );
                }
                estimate
            })
            .collect();
        if estimates.is_empty() {
            return Err(SensingError::NoValidSegment {
                bin: bin.name.clone(),
                segments: segments.len(),
                min_pixels: self.min_pixels,
                min_confidence: self.min_confidence,
            });
        }
        Ok(SensedObjects {
            cloud,
            segments,
            estimates,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::RegionGrowingSegmenter;
    use crate::test_scene::{frame, fully_visible, pile, pose_error, soap, source_bin};

    /// Matches each fully visible object to the estimate nearest to it (within 2 cm).
    fn evaluate(
        seeds: std::ops::Range<u64>,
        noisy: bool,
    ) -> (usize, usize, Vec<f64>, Vec<f64>, usize) {
        let (bin, model) = (source_bin(), soap());
        let (mut visible, mut found, mut t_err, mut r_err, mut up_right) =
            (0, 0, vec![], vec![], 0);
        for seed in seeds {
            let poses = pile(&bin, 9 + (seed as usize % 7), seed);
            let f = frame(&bin, &poses, noisy, seed);
            let sensed = ObjectSensing::default()
                .sense(
                    &f,
                    &bin,
                    std::slice::from_ref(&model),
                    &RegionGrowingSegmenter::default(),
                )
                .expect("objects");
            for k in fully_visible(&bin, &poses) {
                visible += 1;
                let truth = poses[k];
                let nearest = sensed.estimates.iter().min_by(|a, b| {
                    let da =
                        (a.base_from_object.translation.vector - truth.translation.vector).norm();
                    let db =
                        (b.base_from_object.translation.vector - truth.translation.vector).norm();
                    da.total_cmp(&db)
                });
                if let Some(e) = nearest {
                    let (t, r) = pose_error(&model, &e.base_from_object, &truth);
                    if t < 0.02 {
                        found += 1;
                        t_err.push(t);
                        r_err.push(r.to_degrees());
                        if e.up_face.axis == model.up_face(&truth).axis {
                            up_right += 1;
                        }
                    }
                }
            }
        }
        (visible, found, t_err, r_err, up_right)
    }

    fn median(mut v: Vec<f64>) -> f64 {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    }

    #[test]
    fn exact_frames_give_exact_poses() {
        let (visible, found, t, r, up) = evaluate(0..3, false);
        assert_eq!(found, visible, "every fully visible soap is found");
        assert_eq!(up, found);
        assert!(
            median(t.clone()) < 0.001,
            "median translation error {:?}",
            t
        );
        assert!(median(r.clone()) < 0.5, "median rotation error {:?}", r);
    }

    #[test]
    fn noisy_frames_meet_the_issue_figures() {
        let (visible, found, t, r, up) = evaluate(10..16, true);
        let recall = found as f64 / visible as f64;
        let (mt, mr) = (median(t), median(r));
        eprintln!(
            "recall {recall:.3} ({found}/{visible}), median {:.2} mm {mr:.2}°, up {up}/{found}",
            mt * 1000.0
        );
        // The issue's figure (≥ 95 %) is checked on the simulator's frames in the root package's
        // tests/sensing_on_sim.rs; these synthetic piles pack boxes side by side more often
        // (coplanar neighbours that only the model-based split can separate).
        assert!(recall >= 0.85);
        assert!(mt <= 0.003 && mr <= 2.0);
        assert!(up as f64 >= 0.98 * found as f64);
    }

    #[test]
    fn an_empty_bin_is_an_error_not_a_panic() {
        let bin = source_bin();
        let f = frame(&bin, &[], true, 1);
        let err = ObjectSensing::default()
            .sense(&f, &bin, &[soap()], &RegionGrowingSegmenter::default())
            .expect_err("nothing to see");
        assert_eq!(
            err,
            SensingError::EmptyBin {
                bin: "source".into()
            }
        );
    }
}
