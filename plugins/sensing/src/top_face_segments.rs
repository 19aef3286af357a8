//! Step 7 of sensing: the top faces of the objects in the target bin, one segment per object,
//! the input of fine correction (the paper's `TopFaceSegments()` of Algorithm 4).
//!
//! As the paper describes, the background, the bin, the arm, the tool and the objects' side
//! faces are removed from the cloud: cropping to the bin's inner volume drops the background,
//! floor and walls and anything far above the rim (the arm); a vertical cylinder around the
//! tool's axis drops the tool; a normal tilted more than `max_tilt` from the bin's up axis is a
//! side face. What is left is grown into planar facets, one per top face. Tightly packed boxes of
//! one height can show one continuous top: when the model is known, a facet with the area of
//! two faces or more is split along the lattice of the model's face, aligned with the facet's
//! minimum-area rectangle (a grid packing's faces are the cells of that lattice).

use tightpack_workcell::nalgebra::{Point2, Point3, Vector2, Vector3};
use tightpack_workcell::scene::Bin;
use tightpack_workcell::{CuboidModel, FaceAxis, PointCloud, Pose, RgbdFrame, TopFaceSegment};

use crate::face_rectangle::{convex_hull, min_area_angle};
use crate::{
    CloudPreparation, CuboidPoseEstimator, Facet, FacetGrowing, InstanceSegment, OrganisedCloud,
    PlaneFit, SensingError, facet_adjacency, grow_facets, prepare_cloud,
};

/// Settings of top-face segmentation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TopFaceSegmentation {
    /// Cloud preparation (the bin crop).
    pub preparation: CloudPreparation,
    /// Facet growing over the remaining points.
    pub growing: FacetGrowing,
    /// Normals tilted more than this from the bin's up axis (radians) are side faces.
    pub max_tilt: f64,
    /// Segments with fewer pixels are dropped.
    pub min_pixels: usize,
    /// Radius around the tool axis (metres) in which points are the tool.
    pub tool_radius: f64,
    /// Area of a facet, in model top faces, from which it is split (see the module docs).
    pub split_ratio: f64,
    /// With a model, segments smaller than this share of its top face are slivers (a strip of a
    /// side face, a crease) and are dropped.
    pub min_face_share: f64,
    /// Pose estimation of each top face, when the model is given.
    pub estimator: CuboidPoseEstimator,
    /// Touching facets whose normals agree to this cosine (and whose centroids lie within
    /// `coplanar_distance` of each other's plane) are one face.
    pub coplanar_cos: f64,
    /// See `coplanar_cos`, metres.
    pub coplanar_distance: f64,
}

impl Default for TopFaceSegmentation {
    fn default() -> Self {
        TopFaceSegmentation {
            preparation: CloudPreparation::default(),
            // Tops tilted by a few degrees are what fine correction looks for: growth must stop
            // at such a tilt change, so the facet angle is near the normals' noise.
            growing: FacetGrowing {
                neighbour_angle_deg: 6.0,
                facet_angle_deg: 4.0,
                ..FacetGrowing::default()
            },
            max_tilt: 25f64.to_radians(),
            min_pixels: 150,
            tool_radius: 0.03,
            split_ratio: 1.6,
            min_face_share: 0.25,
            estimator: CuboidPoseEstimator::default(),
            coplanar_cos: 3f64.to_radians().cos(),
            coplanar_distance: 0.003,
        }
    }
}

/// The area a pixel's point covers on a surface with normal `n`, square metres.
fn pixel_area(cloud: &OrganisedCloud, i: usize, n: &Vector3<f64>) -> f64 {
    let z = cloud.depth[i];
    let view = (cloud.camera_position() - cloud.points[i]).normalize();
    let slant = n.dot(&view).abs().max(0.2);
    (z / cloud.intrinsics.fx) * (z / cloud.intrinsics.fy) / slant
}

/// Splits the pixels of one continuous top made of several faces of a grid packing into the
/// lattice cells of the model face `(a, b)`: the top's minimum-area rectangle gives the grid's
/// orientation and origin, the side lengths the cell counts.
fn split_lattice(
    cloud: &OrganisedCloud,
    pixels: &[usize],
    plane: &PlaneFit,
    (a, b): (f64, f64),
) -> Vec<Vec<usize>> {
    let (e1, e2) = plane.basis();
    let planar: Vec<Point2<f64>> = pixels
        .iter()
        .map(|&i| {
            let d = cloud.points[i] - plane.centroid;
            Point2::new(d.dot(&e1), d.dot(&e2))
        })
        .collect();
    let hull = convex_hull(&planar);
    if hull.len() < 3 {
        return vec![pixels.to_vec()];
    }
    let theta = min_area_angle(&hull);
    let (u, v) = (
        Vector2::new(theta.cos(), theta.sin()),
        Vector2::new(-theta.sin(), theta.cos()),
    );
    let (mut lo_u, mut hi_u, mut lo_v, mut hi_v) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for p in &planar {
        let (x, y) = (p.coords.dot(&u), p.coords.dot(&v));
        lo_u = lo_u.min(x);
        hi_u = hi_u.max(x);
        lo_v = lo_v.min(y);
        hi_v = hi_v.max(y);
    }
    let (w, h) = (hi_u - lo_u, hi_v - lo_v);
    let misfit = |cu: f64, cv: f64| {
        ((w / cu) - (w / cu).round()).abs() + ((h / cv) - (h / cv).round()).abs()
    };
    let (cu, cv) = if misfit(a, b) <= misfit(b, a) {
        (a, b)
    } else {
        (b, a)
    };
    let (m, n) = (
        ((w / cu).round() as usize).max(1),
        ((h / cv).round() as usize).max(1),
    );
    let mut cells = vec![Vec::new(); m * n];
    for (p, &i) in planar.iter().zip(pixels) {
        let (x, y) = (p.coords.dot(&u) - lo_u, p.coords.dot(&v) - lo_v);
        let (ci, cj) = (
            ((x / w * m as f64) as usize).min(m - 1),
            ((y / h * n as f64) as usize).min(n - 1),
        );
        cells[ci * n + cj].push(i);
    }
    cells
}

impl TopFaceSegmentation {
    /// Joins touching facets that lie on one plane: growth with a facet angle near the normals'
    /// noise can cut one face in parts.
    fn merge_coplanar(
        &self,
        cloud: &OrganisedCloud,
        facets: Vec<Facet>,
        labels: &[u32],
    ) -> Vec<Facet> {
        let mut parent: Vec<usize> = (0..facets.len()).collect();
        fn root(parent: &mut [usize], mut i: usize) -> usize {
            while parent[i] != i {
                parent[i] = parent[parent[i]];
                i = parent[i];
            }
            i
        }
        for ((a, b), count) in facet_adjacency(cloud, labels, 4, 0.01) {
            let (pa, pb) = (&facets[a as usize].plane, &facets[b as usize].plane);
            let coplanar = count >= 5
                && pa.normal.dot(&pb.normal) >= self.coplanar_cos
                && pa.distance(&pb.centroid).abs() <= self.coplanar_distance
                && pb.distance(&pa.centroid).abs() <= self.coplanar_distance;
            if coplanar {
                let (ra, rb) = (root(&mut parent, a as usize), root(&mut parent, b as usize));
                if ra != rb {
                    parent[ra.max(rb)] = ra.min(rb);
                }
            }
        }
        let mut groups: std::collections::BTreeMap<usize, Vec<usize>> = Default::default();
        for f in 0..facets.len() {
            let r = root(&mut parent, f);
            groups.entry(r).or_default().push(f);
        }
        let camera = cloud.camera_position();
        groups
            .into_values()
            .filter_map(|members| {
                let pixels: Vec<usize> = members
                    .iter()
                    .flat_map(|&f| facets[f].pixels.iter().copied())
                    .collect();
                let plane = PlaneFit::fit(pixels.iter().map(|&i| &cloud.points[i]))?
                    .oriented_towards(&camera);
                Some(Facet { pixels, plane })
            })
            .collect()
    }

    /// The top-face segments of the objects in `bin` seen in `frame` (see the module docs).
    /// With `base_from_tool`, the tool is cut out; with `model` (and the face class the placed
    /// objects rest on, whose face is on top), merged tops are split and each segment gets a pose.
    pub fn segments(
        &self,
        frame: &RgbdFrame,
        bin: &Bin,
        model: Option<(&CuboidModel, FaceAxis)>,
        base_from_tool: Option<&Pose>,
    ) -> Result<Vec<TopFaceSegment>, SensingError> {
        let mut cloud = prepare_cloud(frame, bin, &self.preparation)?;
        let up = bin.base_from_bin.rotation * Vector3::z();
        let cos_tilt = self.max_tilt.cos();
        for i in 0..cloud.len() {
            if !cloud.valid[i] {
                continue;
            }
            let p = cloud.points[i];
            let tool = base_from_tool.is_some_and(|t| {
                let q = t.inverse_transform_point(&p);
                q.x.hypot(q.y) < self.tool_radius && q.z < 0.005
            });
            let side = cloud.normals[i] != Vector3::zeros() && cloud.normals[i].dot(&up) < cos_tilt;
            if tool || side {
                cloud.valid[i] = false;
            }
        }
        let (facets, labels) = grow_facets(&cloud, None, &self.growing);
        let facets = self.merge_coplanar(&cloud, facets, &labels);
        let face_area = model.map(|(m, axis)| {
            let (a, b) = m.face_dims(axis);
            a * b
        });
        let mut groups: Vec<Vec<usize>> = Vec::new();
        for facet in facets {
            if facet.plane.normal.dot(&up).abs() < cos_tilt || facet.pixels.len() < self.min_pixels
            {
                continue;
            }
            let area: f64 = facet
                .pixels
                .iter()
                .map(|&i| pixel_area(&cloud, i, &facet.plane.normal))
                .sum();
            let k = face_area
                .map(|fa| area / fa)
                .filter(|r| *r >= self.split_ratio)
                .map(|r| r.round() as usize)
                .unwrap_or(1);
            if face_area.is_some_and(|fa| area < self.min_face_share * fa) {
                continue;
            }
            if k >= 2
                && let Some((m, axis)) = model
            {
                groups.extend(split_lattice(
                    &cloud,
                    &facet.pixels,
                    &facet.plane,
                    m.face_dims(axis),
                ));
            } else {
                groups.push(facet.pixels);
            }
        }
        let mut segments = Vec::new();
        for pixels in groups.into_iter().filter(|g| g.len() >= self.min_pixels) {
            let points: Vec<Point3<f64>> = pixels.iter().map(|&i| cloud.points[i]).collect();
            let Some(plane) = PlaneFit::fit(&points) else {
                continue;
            };
            let normal = if plane.normal.dot(&up) < 0.0 {
                -plane.normal
            } else {
                plane.normal
            };
            let id = segments.len() as u32;
            let base_from_object = model.and_then(|(m, _)| {
                let segment = InstanceSegment {
                    id,
                    pixels: pixels.clone(),
                    confidence: 1.0,
                };
                self.estimator.fit(&cloud, &segment, m).map(|f| f.pose)
            });
            let normals = pixels.iter().map(|&i| cloud.normals[i]).collect();
            segments.push(TopFaceSegment {
                segment: id,
                centroid: plane.centroid,
                normal,
                cloud: PointCloud {
                    labels: Some(vec![id; points.len()]),
                    points,
                    normals: Some(normals),
                },
                base_from_object,
            });
        }
        Ok(segments)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_scene::{
        base_from_camera, intrinsics, render_boxes, resting, soap, sr300_noise,
    };
    use crate::{RenderBox, render_box_scene};
    use tightpack_workcell::nalgebra::{Translation3, UnitQuaternion};

    fn target_bin() -> Bin {
        Bin::new(
            "target",
            Pose::translation(0.55, 0.45, 0.02),
            // A 3×3 grid of soaps, 90 × 60 each, with no clearance.
            Vector3::new(0.27, 0.18, 0.08),
            0.01,
            crate::test_scene::source_bin().wall_compliance,
        )
    }

    /// Nine soaps in a tight grid, one of them tilted; a tool over the bin.
    fn grid(tilted: usize) -> (Vec<Pose>, Vec<RenderBox>, Pose) {
        let bin = target_bin();
        let floor = bin.floor_centre();
        let mut poses = Vec::new();
        for k in 0..9 {
            let (i, j) = ((k % 3) as f64 - 1.0, (k / 3) as f64 - 1.0);
            let mut rotation = resting(FaceAxis::Z, 0.0);
            let mut z = floor.z + 0.015;
            if k == tilted {
                rotation = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.12) * rotation;
                z += 0.004;
            }
            poses.push(Pose::from_parts(
                Translation3::new(floor.x + 0.09 * i + 0.0007 * j, floor.y + 0.06 * j, z),
                rotation,
            ));
        }
        let mut boxes = render_boxes(&bin, &poses);
        let tool = tightpack_workcell::pose::top_down_pose(
            Vector3::new(floor.x + 0.2, floor.y, floor.z + 0.15),
            0.0,
        );
        boxes.push(RenderBox {
            pose: Pose::from_parts(
                Translation3::new(floor.x + 0.2, floor.y, floor.z + 0.25),
                UnitQuaternion::identity(),
            ),
            half_extents: Vector3::new(0.015, 0.015, 0.1),
            instance: None,
            colour: [50, 50, 50],
        });
        (poses, boxes, tool)
    }

    #[test]
    fn one_segment_per_object_of_a_tight_grid() {
        let bin = target_bin();
        let (poses, boxes, tool) = grid(4);
        let noise = sr300_noise();
        let frame = render_box_scene(
            "target_camera",
            intrinsics(),
            base_from_camera(&bin),
            &boxes,
            Some(&noise),
            9,
        );
        let model = soap();
        let segments = TopFaceSegmentation::default()
            .segments(&frame, &bin, Some((&model, FaceAxis::Z)), Some(&tool))
            .expect("segments");
        assert_eq!(
            segments.len(),
            9,
            "centroids {:?}",
            segments.iter().map(|s| s.centroid).collect::<Vec<_>>()
        );
        for pose in &poses {
            let top = pose * Point3::new(0.0, 0.0, 0.015);
            let nearest = segments
                .iter()
                .map(|s| ((s.centroid.x - top.x).hypot(s.centroid.y - top.y), s))
                .min_by(|a, b| a.0.total_cmp(&b.0))
                .expect("a segment");
            assert!(
                nearest.0 < 0.006,
                "top face centre {top:?} is {} mm from its segment",
                nearest.0 * 1e3
            );
            let truth_normal = pose.rotation * Vector3::z();
            assert!(nearest.1.normal.dot(&truth_normal) > 0.2f64.to_radians().cos().min(0.999));
            assert!(nearest.1.base_from_object.is_some());
        }
        // No segment reaches up to the tool.
        assert!(segments.iter().all(|s| {
            s.cloud
                .points
                .iter()
                .all(|p| p.z < bin.floor_centre().z + 0.06)
        }));
    }
}
