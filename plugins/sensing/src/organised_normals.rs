//! Surface normals of an organised cloud from integral images of its image-space gradients.
//!
//! The "average 3D gradient" method of Holzer et al. (2012), as in PCL's integral-image normal
//! estimation: the horizontal and vertical central differences of the 3D points are averaged over
//! a square window with summed-area tables, and the normal is their cross product. The cost per
//! pixel is constant whatever the window, which is what lets a 640×480 frame be done in a few
//! milliseconds. A central difference across a depth jump is left out of the sums, so normals
//! near an object's edge come from the object's own surface.

use tightpack_workcell::nalgebra::Vector3;

use crate::OrganisedCloud;
use crate::zeroed_buffers::zero_vectors;

/// Parameters of the integral-image normal estimation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NormalEstimation {
    /// Half-width of the averaging window, pixels (the window is `2r+1` square).
    pub window_radius: usize,
    /// A central difference whose depth change exceeds this (metres) crosses a depth edge and is
    /// left out.
    pub max_depth_step: f64,
    /// Fraction of the window's differences that must be present for a normal to be given.
    pub min_support: f64,
}

impl Default for NormalEstimation {
    fn default() -> Self {
        NormalEstimation {
            window_radius: 4,
            max_depth_step: 0.008,
            min_support: 0.3,
        }
    }
}

/// Summed-area tables of 3-vectors with a count over a rectangle of the image (the region of
/// interest: only the rows and columns that hold valid pixels), kept for a few rows at a time.
///
/// A window of `2r+1` rows reads two table rows at most `2r+1` apart, and the window moves
/// down one row at a time: so only the last `2r+2` table rows are kept, in a ring, and each
/// is computed once from the one above exactly as the whole table would be (the same sums
/// in the same order, so the same values to the bit). The ring stays in the cache where the
/// whole table (tens of megabytes of fresh memory a frame) did not.
struct SummedAreaRows {
    /// First image row and column of the region.
    row0: usize,
    col0: usize,
    /// Columns of the region plus one (the zero column).
    stride: usize,
    /// Table rows kept: `2r+2`.
    slots: usize,
    /// The next table row to compute (table row `k` sums image rows `row0..row0 + k`).
    next: usize,
    /// `slots` table rows of `stride` entries: `[Σx, Σy, Σz, count]`.
    sums: Vec<[f64; 4]>,
}

impl SummedAreaRows {
    fn new(rows: &std::ops::Range<usize>, cols: &std::ops::Range<usize>, radius: usize) -> Self {
        let stride = cols.len() + 1;
        let slots = 2 * radius + 2;
        SummedAreaRows {
            row0: rows.start,
            col0: cols.start,
            stride,
            slots,
            // Table row 0 (no image row yet) is zero.
            next: 1,
            sums: vec![[0.0; 4]; stride * slots],
        }
    }

    /// Computes table rows up to `last` (inclusive) from the image rows above it, each table
    /// row being the one above plus the running sums of `sample(row, column)` along its row.
    fn advance_to(
        &mut self,
        last: usize,
        mut sample: impl FnMut(usize, usize) -> Option<Vector3<f64>>,
    ) {
        let s = self.stride;
        while self.next <= last {
            let k = self.next;
            let (above, current) = ((k - 1) % self.slots, k % self.slots);
            let r = self.row0 + k - 1;
            let mut row = [0.0f64; 4];
            self.sums[current * s] = [0.0; 4];
            for c in 0..s - 1 {
                if let Some(g) = sample(r, self.col0 + c) {
                    row[0] += g.x;
                    row[1] += g.y;
                    row[2] += g.z;
                    row[3] += 1.0;
                }
                let a = self.sums[above * s + c + 1];
                self.sums[current * s + c + 1] =
                    [a[0] + row[0], a[1] + row[1], a[2] + row[2], a[3] + row[3]];
            }
            self.next += 1;
        }
    }

    /// Sum and count over image rows `r0..r1`, columns `c0..c1` (half-open, inside the
    /// region; table row `r1` must have been computed and `r0` still be kept).
    fn window(&self, r0: usize, r1: usize, c0: usize, c1: usize) -> (Vector3<f64>, f64) {
        let s = self.stride;
        let (t0, t1) = ((r0 - self.row0) % self.slots, (r1 - self.row0) % self.slots);
        let (c0, c1) = (c0 - self.col0, c1 - self.col0);
        let (a, b, c, d) = (
            self.sums[t0 * s + c0],
            self.sums[t0 * s + c1],
            self.sums[t1 * s + c0],
            self.sums[t1 * s + c1],
        );
        let v = |k: usize| d[k] - b[k] - c[k] + a[k];
        (Vector3::new(v(0), v(1), v(2)), v(3))
    }
}

/// Estimates a normal for every valid pixel of `cloud` (see the module docs), pointing towards
/// the camera. Pixels with too little support keep a zero normal.
pub fn estimate_organised_normals(cloud: &mut OrganisedCloud, params: &NormalEstimation) {
    let (w, h) = (cloud.width, cloud.height);
    cloud.normals = zero_vectors(w * h);
    if w < 3 || h < 3 {
        return;
    }
    // The region of interest: the bounding rectangle of the valid pixels.
    let (mut r_lo, mut r_hi, mut c_lo, mut c_hi) = (h, 0, w, 0);
    for (r, row) in cloud.valid.chunks_exact(w).take(h).enumerate() {
        if let (Some(first), Some(last)) =
            (row.iter().position(|&v| v), row.iter().rposition(|&v| v))
        {
            r_lo = r_lo.min(r);
            r_hi = r + 1;
            c_lo = c_lo.min(first);
            c_hi = c_hi.max(last + 1);
        }
    }
    if r_lo >= r_hi {
        return;
    }
    let radius = params.window_radius.max(1);
    let (rows, cols) = (r_lo..r_hi, c_lo..c_hi);
    let camera = cloud.camera_position();
    let OrganisedCloud {
        points,
        depth,
        valid,
        normals,
        ..
    } = cloud;
    let (points, depth, valid) = (&points[..], &depth[..], &valid[..]);
    let difference = |a: usize, b: usize| -> Option<Vector3<f64>> {
        (valid[a] && valid[b] && (depth[a] - depth[b]).abs() <= params.max_depth_step)
            .then(|| points[b] - points[a])
    };
    let horizontal_at = |r: usize, c: usize| {
        (c > 0 && c + 1 < w)
            .then(|| difference(r * w + c - 1, r * w + c + 1))
            .flatten()
    };
    let vertical_at = |r: usize, c: usize| {
        (r > 0 && r + 1 < h)
            .then(|| difference((r - 1) * w + c, (r + 1) * w + c))
            .flatten()
    };
    let mut horizontal = SummedAreaRows::new(&rows, &cols, radius);
    let mut vertical = SummedAreaRows::new(&rows, &cols, radius);
    let full = ((2 * radius + 1) * (2 * radius + 1)) as f64;
    let min_count = (params.min_support * full).max(3.0);
    for r in rows.clone() {
        let (r0, r1) = (
            r.saturating_sub(radius).max(r_lo),
            (r + radius + 1).min(r_hi),
        );
        horizontal.advance_to(r1 - r_lo, horizontal_at);
        vertical.advance_to(r1 - r_lo, vertical_at);
        for c in cols.clone() {
            let i = r * w + c;
            if !valid[i] {
                continue;
            }
            let (c0, c1) = (
                c.saturating_sub(radius).max(c_lo),
                (c + radius + 1).min(c_hi),
            );
            let (gx, nx) = horizontal.window(r0, r1, c0, c1);
            let (gy, ny) = vertical.window(r0, r1, c0, c1);
            if nx < min_count || ny < min_count {
                continue;
            }
            let n = gx.cross(&gy);
            let norm = n.norm();
            if norm <= f64::EPSILON {
                continue;
            }
            let mut n = n / norm;
            if n.dot(&(camera - points[i])) < 0.0 {
                n = -n;
            }
            normals[i] = n;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_scene;
    use crate::{CloudPreparation, organise_frame};

    /// The estimation as it was first written, with whole summed-area tables: the rolling
    /// rows must give the very same normals, to the bit.
    fn whole_table_normals(cloud: &OrganisedCloud, params: &NormalEstimation) -> Vec<Vector3<f64>> {
        let (w, h) = (cloud.width, cloud.height);
        let mut normals = vec![Vector3::zeros(); w * h];
        let (mut r_lo, mut r_hi, mut c_lo, mut c_hi) = (h, 0, w, 0);
        for r in 0..h {
            for c in 0..w {
                if cloud.valid[r * w + c] {
                    r_lo = r_lo.min(r);
                    r_hi = r_hi.max(r + 1);
                    c_lo = c_lo.min(c);
                    c_hi = c_hi.max(c + 1);
                }
            }
        }
        if r_lo >= r_hi {
            return normals;
        }
        let radius = params.window_radius.max(1);
        let difference = |a: usize, b: usize| -> Option<Vector3<f64>> {
            (cloud.valid[a]
                && cloud.valid[b]
                && (cloud.depth[a] - cloud.depth[b]).abs() <= params.max_depth_step)
                .then(|| cloud.points[b] - cloud.points[a])
        };
        let table = |sample: &dyn Fn(usize) -> Option<Vector3<f64>>| {
            let (width, height) = (c_hi - c_lo, r_hi - r_lo);
            let stride = width + 1;
            let mut sums = vec![[0.0f64; 4]; stride * (height + 1)];
            for r in 0..height {
                let mut row = [0.0f64; 4];
                let base = (r_lo + r) * w + c_lo;
                for c in 0..width {
                    if let Some(g) = sample(base + c) {
                        row[0] += g.x;
                        row[1] += g.y;
                        row[2] += g.z;
                        row[3] += 1.0;
                    }
                    let above = sums[r * stride + c + 1];
                    sums[(r + 1) * stride + c + 1] = [
                        above[0] + row[0],
                        above[1] + row[1],
                        above[2] + row[2],
                        above[3] + row[3],
                    ];
                }
            }
            move |r0: usize, r1: usize, c0: usize, c1: usize| {
                let (r0, r1, c0, c1) = (r0 - r_lo, r1 - r_lo, c0 - c_lo, c1 - c_lo);
                let (a, b, c, d) = (
                    sums[r0 * stride + c0],
                    sums[r0 * stride + c1],
                    sums[r1 * stride + c0],
                    sums[r1 * stride + c1],
                );
                let v = |k: usize| d[k] - b[k] - c[k] + a[k];
                (Vector3::new(v(0), v(1), v(2)), v(3))
            }
        };
        let horizontal = table(&|i| {
            let c = i % w;
            (c > 0 && c + 1 < w)
                .then(|| difference(i - 1, i + 1))
                .flatten()
        });
        let vertical = table(&|i| {
            let r = i / w;
            (r > 0 && r + 1 < h)
                .then(|| difference(i - w, i + w))
                .flatten()
        });
        let full = ((2 * radius + 1) * (2 * radius + 1)) as f64;
        let min_count = (params.min_support * full).max(3.0);
        let camera = cloud.camera_position();
        for r in r_lo..r_hi {
            let (r0, r1) = (
                r.saturating_sub(radius).max(r_lo),
                (r + radius + 1).min(r_hi),
            );
            for c in c_lo..c_hi {
                let i = r * w + c;
                if !cloud.valid[i] {
                    continue;
                }
                let (c0, c1) = (
                    c.saturating_sub(radius).max(c_lo),
                    (c + radius + 1).min(c_hi),
                );
                let (gx, nx) = horizontal(r0, r1, c0, c1);
                let (gy, ny) = vertical(r0, r1, c0, c1);
                if nx < min_count || ny < min_count {
                    continue;
                }
                let n = gx.cross(&gy);
                let norm = n.norm();
                if norm <= f64::EPSILON {
                    continue;
                }
                let mut n = n / norm;
                if n.dot(&(camera - cloud.points[i])) < 0.0 {
                    n = -n;
                }
                normals[i] = n;
            }
        }
        normals
    }

    #[test]
    fn rolling_rows_give_the_normals_of_whole_tables() {
        let bin = test_scene::source_bin();
        let preparation = CloudPreparation::default();
        let bits = |n: &[Vector3<f64>]| -> Vec<[u64; 3]> {
            n.iter()
                .map(|v| [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()])
                .collect()
        };
        let mut compared = 0;
        for seed in 0..3 {
            let poses = test_scene::pile(&bin, 9, seed);
            let frame = test_scene::frame(&bin, &poses, true, seed);
            for radius in [1, 2, 4, 7] {
                let params = NormalEstimation {
                    window_radius: radius,
                    ..NormalEstimation::default()
                };
                let cloud =
                    organise_frame(&frame, &params, |p| preparation.keeps(&bin, p)).expect("cloud");
                let reference = whole_table_normals(&cloud, &params);
                assert_eq!(
                    bits(&cloud.normals),
                    bits(&reference),
                    "seed {seed} radius {radius}"
                );
                compared += cloud
                    .normals
                    .iter()
                    .filter(|n| **n != Vector3::zeros())
                    .count();
            }
        }
        assert!(compared > 10_000, "{compared} normals compared");
    }
}
