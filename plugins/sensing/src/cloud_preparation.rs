//! Step 1 of sensing: depth to a base-frame cloud, cropped to the bin, floor and walls removed,
//! normals estimated.

use tightpack_workcell::RgbdFrame;
use tightpack_workcell::nalgebra::{Point3, Vector3};
use tightpack_workcell::scene::Bin;

use crate::zeroed_buffers::origin_points;
use crate::{NormalEstimation, OrganisedCloud, SensingError, estimate_organised_normals};

/// How a frame is turned into the cloud that segmentation works on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CloudPreparation {
    /// Points closer than this to the bin floor (metres, along the bin's z) are floor.
    pub floor_margin: f64,
    /// Points closer than this to a wall's inner face (metres) whose normal faces into the bin
    /// are wall.
    pub wall_margin: f64,
    /// How far above the bin's rim objects may still stick out, metres; higher points are the
    /// arm or the tool.
    pub above_rim: f64,
    /// Normal estimation settings.
    pub normals: NormalEstimation,
    /// With fewer valid points than this the bin counts as empty (a few floor points the depth
    /// noise lifted above the floor margin are not an object).
    pub min_points: usize,
}

impl Default for CloudPreparation {
    fn default() -> Self {
        CloudPreparation {
            floor_margin: 0.005,
            wall_margin: 0.005,
            above_rim: 0.06,
            normals: NormalEstimation::default(),
            min_points: 100,
        }
    }
}

impl CloudPreparation {
    /// `true` when a base-frame point lies in the bin's inner volume above the floor margin
    /// and below the rim plus `above_rim` (walls are told apart by their normals afterwards).
    pub fn keeps(&self, bin: &Bin, p: &Point3<f64>) -> bool {
        let q = bin.base_from_bin.inverse_transform_point(p);
        let h = bin.inner_size / 2.0;
        q.x.abs() <= h.x
            && q.y.abs() <= h.y
            && q.z >= self.floor_margin
            && q.z <= bin.inner_size.z + self.above_rim
    }

    /// `true` when a point (with its normal) is the inside of a wall: within `wall_margin` of
    /// it, facing into the bin. An object pressed against a wall keeps its top face, whose
    /// normal is not the wall's.
    pub fn is_wall(&self, bin: &Bin, p: &Point3<f64>, normal: &Vector3<f64>) -> bool {
        let q = bin.base_from_bin.inverse_transform_point(p);
        let n = bin.base_from_bin.inverse_transform_vector(normal);
        let h = bin.inner_size / 2.0;
        let near_x = q.x.abs() > h.x - self.wall_margin;
        let near_y = q.y.abs() > h.y - self.wall_margin;
        // A point without a normal next to a wall is taken as wall.
        let unknown = *normal == Vector3::zeros();
        (near_x && (unknown || n.x.abs() > 0.7)) || (near_y && (unknown || n.y.abs() > 0.7))
    }
}

/// Deprojects `frame` into an organised base-frame cloud; a pixel is valid when it measured a
/// depth and `keep` accepts its point. Normals are then estimated on the valid pixels.
pub fn organise_frame(
    frame: &RgbdFrame,
    normals: &NormalEstimation,
    keep: impl Fn(&Point3<f64>) -> bool,
) -> Result<OrganisedCloud, SensingError> {
    let intr = frame.intrinsics;
    let (w, h) = (intr.width as usize, intr.height as usize);
    if frame.depth.len() != w * h {
        return Err(SensingError::MalformedFrame {
            camera: frame.camera.clone(),
            width: intr.width,
            height: intr.height,
            depth_len: frame.depth.len(),
        });
    }
    // Zeroed buffers: only the measured pixels are written (see `zeroed_buffers`).
    let mut points = origin_points(w * h);
    let mut depth = vec![0.0; w * h];
    let mut valid = vec![false; w * h];
    // The deprojection's `(u - cx) / fx` per column and `(v - cy) / fy` per row, computed
    // once: `intr.deproject(u, v, z)` is these times `z`, the same operations in the same
    // order.
    let ray_x: Vec<f64> = (0..w).map(|c| (c as f64 - intr.cx) / intr.fx).collect();
    let rows = frame
        .depth
        .chunks_exact(w.max(1))
        .zip(points.chunks_exact_mut(w.max(1)))
        .zip(depth.chunks_exact_mut(w.max(1)))
        .zip(valid.chunks_exact_mut(w.max(1)));
    for (r, (((measured, points), depth), valid)) in rows.enumerate() {
        let ray_y = (r as f64 - intr.cy) / intr.fy;
        for ((((&z, &rx), p), d), v) in measured
            .iter()
            .zip(&ray_x)
            .zip(points.iter_mut())
            .zip(depth.iter_mut())
            .zip(valid.iter_mut())
        {
            let z = z as f64;
            if !(z > 0.0 && z.is_finite()) {
                continue;
            }
            *p = frame.base_from_camera * Point3::new(rx * z, ray_y * z, z);
            *d = z;
            *v = keep(p);
        }
    }
    let mut cloud = OrganisedCloud {
        width: w,
        height: h,
        points,
        depth,
        valid,
        // Filled by the normal estimation.
        normals: Vec::new(),
        intrinsics: intr,
        base_from_camera: frame.base_from_camera,
    };
    estimate_organised_normals(&mut cloud, normals);
    Ok(cloud)
}

/// Step 1 (the paper's input to segmentation): the frame's points inside `bin`'s inner volume,
/// without the floor, the walls or anything above the rim, with normals.
///
/// Fails with [`SensingError::EmptyBin`] when (almost) no point is left.
pub fn prepare_cloud(
    frame: &RgbdFrame,
    bin: &Bin,
    params: &CloudPreparation,
) -> Result<OrganisedCloud, SensingError> {
    let mut cloud = organise_frame(frame, &params.normals, |p| params.keeps(bin, p))?;
    for i in 0..cloud.len() {
        if cloud.valid[i] && params.is_wall(bin, &cloud.points[i], &cloud.normals[i]) {
            cloud.valid[i] = false;
            // Most wall pixels have no normal: writing the zero they hold would touch (and
            // fault in) pages of the zeroed buffer for nothing.
            if cloud.normals[i] != Vector3::zeros() {
                cloud.normals[i] = Vector3::zeros();
            }
        }
    }
    if cloud.valid_count() < params.min_points.max(1) {
        return Err(SensingError::EmptyBin {
            bin: bin.name.clone(),
        });
    }
    Ok(cloud)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_scene;

    #[test]
    fn the_cloud_holds_each_measured_pixel_deprojected() {
        let bin = test_scene::source_bin();
        let preparation = CloudPreparation::default();
        let frame = test_scene::frame(&bin, &test_scene::pile(&bin, 9, 1), true, 1);
        let cloud = organise_frame(&frame, &preparation.normals, |p| preparation.keeps(&bin, p))
            .expect("a cloud");
        let (w, k) = (cloud.width, frame.intrinsics);
        let mut measured = 0;
        for (i, &z) in frame.depth.iter().enumerate() {
            let z = f64::from(z);
            if !(z > 0.0 && z.is_finite()) {
                assert_eq!((cloud.points[i], cloud.depth[i]), (Point3::origin(), 0.0));
                assert!(!cloud.valid[i]);
                continue;
            }
            measured += 1;
            // The per-pixel deprojection, to the bit.
            let p = frame.base_from_camera * k.deproject((i % w) as f64, (i / w) as f64, z);
            let bits = |p: &Point3<f64>| p.coords.map(f64::to_bits);
            assert_eq!(bits(&cloud.points[i]), bits(&p), "pixel {i}");
            assert_eq!(cloud.depth[i].to_bits(), z.to_bits());
            assert_eq!(cloud.valid[i], preparation.keeps(&bin, &p));
        }
        assert!(measured > 10_000, "{measured} measured pixels");
    }
}
