//! Step 3 of sensing: the 6D pose of a cuboid from the faces of it that one segment shows.
//!
//! The segment is split into planar facets; the largest is taken as a face of the box. Its
//! rectangle (see [`crate::fit_face_rectangle`]) is matched against the model's three face
//! classes by edge lengths, an edge hidden under another object only bounding the length from
//! below; the match fixes which model axis is the face normal and which the in-plane edges, and
//! the box centre sits half the model's depth behind the face. A partly hidden face is completed
//! from its real edges. The pose is then refined by point-to-plane ICP against the whole model
//! surface with every point of the segment (side faces included), and the confidence is the
//! ICP inlier fraction times how well the observed edges match the model's.

use tightpack_workcell::nalgebra::{
    Matrix3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3,
};
use tightpack_workcell::{CuboidModel, FaceAxis, ObjectEstimate, PointCloud, Pose};

use crate::Facet;
use crate::facet_growing::grow_segment_facets;
use crate::facet_labels::FacetLabels;
use crate::{
    FaceRectangle, FacetGrowing, InstanceSegment, OrganisedCloud, PointToPlaneIcp,
    fit_face_rectangle,
};

/// Settings of cuboid pose estimation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CuboidPoseEstimator {
    /// Facet growing inside a segment.
    pub growing: FacetGrowing,
    /// ICP refinement.
    pub icp: PointToPlaneIcp,
    /// Edge-length error (metres) that costs nothing in the confidence (noise and pixel size).
    pub edge_tolerance: f64,
    /// Scale (metres) of the exponential fall of the confidence beyond the tolerance.
    pub edge_scale: f64,
    /// Points used by ICP at most (the segment is subsampled evenly beyond).
    pub icp_points: usize,
    /// Facets whose normals agree to this cosine and whose centroids lie within
    /// `coplanar_distance` of the largest facet's plane are parts of the same face.
    pub coplanar_cos: f64,
    /// See `coplanar_cos`, metres.
    pub coplanar_distance: f64,
}

impl Default for CuboidPoseEstimator {
    fn default() -> Self {
        CuboidPoseEstimator {
            growing: FacetGrowing {
                min_pixels: 20,
                ..FacetGrowing::default()
            },
            icp: PointToPlaneIcp::default(),
            edge_tolerance: 0.003,
            edge_scale: 0.006,
            icp_points: 1500,
            coplanar_cos: 5f64.to_radians().cos(),
            coplanar_distance: 0.003,
        }
    }
}

/// A pose fitted to one segment.
#[derive(Debug, Clone, PartialEq)]
pub struct CuboidFit {
    /// `base_from_object`.
    pub pose: Pose,
    /// Confidence in `[0, 1]`.
    pub confidence: f64,
    /// The model face class the largest visible facet was matched to.
    pub seen_face: FaceAxis,
    /// The rectangle of that facet.
    pub rectangle: FaceRectangle,
    /// ICP inlier fraction.
    pub inlier_fraction: f64,
    /// How well the visible edges match the model's, `[0, 1]`.
    pub edge_score: f64,
}

impl CuboidPoseEstimator {
    /// Cost of explaining an observed edge length by a model edge: a hidden edge only says the
    /// face is at least that long.
    fn edge_cost(observed: f64, model: f64, hidden: bool) -> f64 {
        if hidden {
            (observed - model).max(0.0) + 0.25 * (model - observed).max(0.0)
        } else {
            (observed - model).abs()
        }
    }

    fn edge_score(&self, observed: f64, model: f64, hidden: bool) -> f64 {
        if hidden {
            // A hidden edge says only that the face is at least this long: the pose along it
            // rests on the one real edge, and is as sure as the share of the edge that is seen.
            let longer = (observed - model - self.edge_tolerance).max(0.0);
            return (observed / model).clamp(0.0, 1.0) * (-longer / self.edge_scale).exp();
        }
        let error = (observed - model).abs();
        (-(error - self.edge_tolerance).max(0.0) / self.edge_scale).exp()
    }

    /// Fits `model` to `segment`'s points; `None` when the segment holds no usable face.
    pub fn fit(
        &self,
        cloud: &OrganisedCloud,
        segment: &InstanceSegment,
        model: &CuboidModel,
    ) -> Option<CuboidFit> {
        let grown = grow_segment_facets(cloud, &segment.pixels, &self.growing);
        self.fit_on(cloud, segment, model, &grown)
    }

    /// [`CuboidPoseEstimator::fit`] on the segment's facets and labels grown already with
    /// this estimator's `growing` (they do not depend on the model: sensing grows them once a
    /// segment for every model and for the split).
    pub(crate) fn fit_on(
        &self,
        cloud: &OrganisedCloud,
        segment: &InstanceSegment,
        model: &CuboidModel,
        (facets, labels): &(Vec<Facet>, FacetLabels),
    ) -> Option<CuboidFit> {
        // Facets on the same plane are one face cut in parts (by an occluder, or by the tool
        // over a held object): each facet with the facets coplanar with it is a candidate face.
        let coplanar_with = |f: &crate::Facet| -> Vec<bool> {
            facets
                .iter()
                .map(|g| {
                    g.plane.normal.dot(&f.plane.normal) >= self.coplanar_cos
                        && f.plane.distance(&g.plane.centroid).abs() <= self.coplanar_distance
                })
                .collect()
        };
        // The reference face: the largest candidate, its pixels counted by how squarely they
        // face the camera (a face seen at a grazing angle has many pixels but poor edges).
        let camera = cloud.camera_position();
        let facing = |f: &crate::Facet| {
            let view = (camera - f.plane.centroid).normalize();
            f.pixels.len() as f64 * f.plane.normal.dot(&view).abs()
        };
        let score = |f: &crate::Facet| -> f64 {
            facets
                .iter()
                .zip(coplanar_with(f))
                .filter(|(_, c)| *c)
                .map(|(g, _)| facing(g))
                .sum()
        };
        let facet = facets.iter().max_by(|a, b| score(a).total_cmp(&score(b)))?;
        let coplanar = coplanar_with(facet);
        let face_pixels: Vec<usize> = facets
            .iter()
            .zip(&coplanar)
            .filter(|(_, c)| **c)
            .flat_map(|(f, _)| f.pixels.iter().copied())
            .collect();
        let plane = crate::PlaneFit::fit(face_pixels.iter().map(|&i| &cloud.points[i]))
            .map(|p| p.oriented_towards(&cloud.camera_position()))
            .unwrap_or(facet.plane);
        let on_face = |j: usize| labels.facet_of(j).is_some_and(|l| coplanar[l as usize]);
        let rect = fit_face_rectangle(cloud, &face_pixels, &plane, on_face)?;
        let hidden_u = rect.occluded[0] || rect.occluded[1];
        let hidden_v = rect.occluded[2] || rect.occluded[3];
        // Match the rectangle to a face class and an in-plane assignment of the model's axes.
        let mut choice: Option<(f64, FaceAxis, bool)> = None;
        for axis in FaceAxis::ALL {
            let [a, b] = CuboidModel::in_plane_axes(axis);
            let (da, db) = (model.size[a.index()], model.size[b.index()]);
            for swap in [false, true] {
                let (du, dv) = if swap { (db, da) } else { (da, db) };
                let cost = Self::edge_cost(rect.extent_u, du, hidden_u)
                    + Self::edge_cost(rect.extent_v, dv, hidden_v);
                if choice.is_none_or(|c| cost < c.0 - 1e-12) {
                    choice = Some((cost, axis, swap));
                }
            }
        }
        let (_, axis, swap) = choice?;
        let [a, b] = CuboidModel::in_plane_axes(axis);
        let (du, dv) = if swap {
            (model.size[b.index()], model.size[a.index()])
        } else {
            (model.size[a.index()], model.size[b.index()])
        };
        let initial = initial_pose(&rect, model, axis, swap, du, dv);
        let stride = segment.pixels.len().div_ceil(self.icp_points.max(1)).max(1);
        let points: Vec<Point3<f64>> = segment
            .pixels
            .iter()
            .step_by(stride)
            .map(|&i| cloud.points[i])
            .collect();
        let refined = self.icp.refine(model, &points, &initial);
        let edge_score = self.edge_score(rect.extent_u, du, hidden_u)
            * self.edge_score(rect.extent_v, dv, hidden_v);
        Some(CuboidFit {
            pose: refined.pose,
            confidence: (refined.inlier_fraction * edge_score).clamp(0.0, 1.0),
            seen_face: axis,
            rectangle: rect,
            inlier_fraction: refined.inlier_fraction,
            edge_score,
        })
    }

    /// Fits `model` to `segment` and packages the result as the workcell's [`ObjectEstimate`].
    pub fn estimate(
        &self,
        cloud: &OrganisedCloud,
        segment: &InstanceSegment,
        model: &CuboidModel,
    ) -> Option<ObjectEstimate> {
        let grown = grow_segment_facets(cloud, &segment.pixels, &self.growing);
        self.estimate_on(cloud, segment, model, &grown)
    }

    /// [`CuboidPoseEstimator::estimate`] on facets grown already, as for
    /// [`CuboidPoseEstimator::fit_on`].
    pub(crate) fn estimate_on(
        &self,
        cloud: &OrganisedCloud,
        segment: &InstanceSegment,
        model: &CuboidModel,
        grown: &(Vec<Facet>, FacetLabels),
    ) -> Option<ObjectEstimate> {
        let fit = self.fit_on(cloud, segment, model, grown)?;
        let points: Vec<Point3<f64>> = segment.pixels.iter().map(|&i| cloud.points[i]).collect();
        let normals = segment.pixels.iter().map(|&i| cloud.normals[i]).collect();
        let mean_z = points.iter().map(|p| p.z).sum::<f64>() / points.len().max(1) as f64;
        Some(ObjectEstimate {
            model: model.name.clone(),
            segment: segment.id,
            base_from_object: fit.pose,
            up_face: model.up_face(&fit.pose),
            confidence: fit.confidence * segment.confidence.clamp(0.0, 1.0),
            mean_z,
            pixel_count: segment.pixels.len(),
            cloud: PointCloud {
                labels: Some(vec![segment.id; points.len()]),
                points,
                normals: Some(normals),
            },
        })
    }
}

/// The box pose from the fitted face: the model's `axis` face on `rect` (its in-plane axes
/// swapped when `swap`, edges `du` × `dv`), the centre moved to complete a partly hidden face
/// from its real edge, the box behind the face.
fn initial_pose(
    rect: &FaceRectangle,
    model: &CuboidModel,
    axis: FaceAxis,
    swap: bool,
    du: f64,
    dv: f64,
) -> Pose {
    let [a, b] = CuboidModel::in_plane_axes(axis);
    // Complete a partly hidden face from its real edge.
    let mut centre = rect.centre;
    let complete = |centre: &mut Point3<f64>,
                    observed: f64,
                    full: f64,
                    lo: bool,
                    hi: bool,
                    dir: &Vector3<f64>| {
        let missing = full - observed;
        if missing > 0.0 && lo != hi {
            let shift = if lo { -missing / 2.0 } else { missing / 2.0 };
            *centre += dir * shift;
        }
    };
    complete(
        &mut centre,
        rect.extent_u,
        du,
        rect.occluded[0],
        rect.occluded[1],
        &rect.axis_u,
    );
    complete(
        &mut centre,
        rect.extent_v,
        dv,
        rect.occluded[2],
        rect.occluded[3],
        &rect.axis_v,
    );
    // Model axes in the base frame: the face normal, and the two edge directions.
    let mut columns = [Vector3::zeros(); 3];
    columns[axis.index()] = rect.normal;
    let (ua, ub) = if swap {
        (rect.axis_v, rect.axis_u)
    } else {
        (rect.axis_u, rect.axis_v)
    };
    columns[a.index()] = ua;
    columns[b.index()] = ub;
    let mut m = Matrix3::from_columns(&columns);
    if m.determinant() < 0.0 {
        columns[b.index()] = -ub;
        m = Matrix3::from_columns(&columns);
    }
    let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m));
    let depth = model.size[axis.index()];
    Pose::from_parts(
        Translation3::from(centre - rect.normal * depth / 2.0),
        rotation,
    )
}
