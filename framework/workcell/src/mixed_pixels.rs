//! Mixed ("flying", "veiling") pixels of a depth image: the pixels at a depth discontinuity
//! whose footprint straddles both surfaces and whose depth reads between them, on neither.
//!
//! Every structured-light or time-of-flight pipeline removes them before it uses a cloud: a
//! flying pixel deprojects to a point in the free space between a near surface and a far
//! one (beside an object standing on a floor, a point in mid-air next to its edge), which a
//! planner takes for an obstacle. The test is the classic step-edge one (the mixed-pixel
//! test of Kinect-class pipelines: a depth strictly between its neighbours' across a jump,
//! both differences large and of opposite sign), made to tell a step from a slanted
//! surface with the camera's own two numbers:
//!
//! - a pixel is **on a surface** when it and the next [`MixedPixelFilter::surface_run`]
//!   pixels beyond it (2) agree pixel to pixel within the noise margin
//!   `m = k · √(σ(z₁)² + σ(z₂)²)` (`σ(z) = axial_base + axial_quadratic · z²` and the
//!   depth unit's rounding, the camera file's noise model; `k = 3`: noise alone parts two
//!   pixels of one surface by more than that in 0.27 % of pairs);
//! - an **edge** is a jump between adjacent measured pixels larger than the camera's
//!   `edge_threshold` (per pixel of distance across a hole): the camera's own definition of
//!   a discontinuity, the one its flying pixels and edge dropouts are made at;
//! - along a row or a column, a pixel is **mixed** when, within [`MixedPixelFilter::reach`]
//!   pixels on either side, the nearest pixel on a surface (looking away from the pixel)
//!   lies on each side, an edge lies between the two, and the pixel's depth lies between
//!   theirs, more than `m` from each: it belongs to neither side. A reach of 2 finds both
//!   sides of an edge whose two pixels are both mixed (each side's last pixel straddles the
//!   edge).
//!
//! The other classic test, the veiling-point one (PCL's `ShadowPoints`: drop a point whose
//! normal is near perpendicular to its viewing ray), was not taken: it cannot tell a mixed
//! pixel from a real face seen at a grazing angle (a bin wall, an object's side near the
//! image border), which it removes by construction; the step test removes only depths lying
//! between two surfaces.
//!
//! What is kept, by construction: both true sides of a step (a pixel within `m` of its own
//! side); every pixel of a plane, however slanted, whose pixel-to-pixel steps stay within
//! the edge threshold (no edge) or all exceed `m` (no surface to stand on: a wall seen at a
//! grazing angle); a thin object or a ridge standing above (or a groove below) both sides
//! (not between them); pixels beside a hole or the image border (the far side is unknown).
//!
//! What is lost with the mixed pixels: a steep face (steps over `m`) imaged over so few
//! pixels between a nearer and a farther surface that both are within reach: all of it over
//! 1 or 2 px, its middle pixel over 3 (a vertical face seen almost end-on, 1.3 mm a pixel at
//! the workcell's 0.62 m; the top face it hangs from is kept, so an object's outline is still
//! bounded by its top face); and on a plane whose steps lie between the margin and the edge
//! threshold (about 6-9 mm a pixel, 78-82° from facing the camera at 0.62 m), the odd pixel
//! where the noise makes one step read over the threshold while the steps beyond it read as
//! a surface on both sides (about 1 % of such a plane's pixels; a surface run of one step
//! instead of two let a tenth of them go); and the last two pixels of a slanted face
//! meeting a step where their step and the noise add up to more than `m` (as a pixel off
//! its surface would: at 0.62 m, 6 % of them on a face tilted 66°, 3 mm a pixel).
//! Flying pixels within `m` of their own surface stay: they read no farther off it than the
//! noise does.
//!
//! Beyond the range where `m` exceeds the edge threshold (σ(z) ≥ threshold / (3√2): 0.86 m
//! for the SR300) only pixels more than `m` off both sides go; the test stays sound.

use crate::RgbdFrame;
use crate::scene::DepthNoise;

/// The mixed-pixel test of a camera (module docs): its edge threshold and noise model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MixedPixelFilter {
    /// Depth jump between adjacent pixels that is a discontinuity, metres (the camera's
    /// `edge_threshold`).
    pub edge_threshold: f64,
    /// Constant part of the camera's axial σ, metres.
    pub axial_base: f64,
    /// Quadratic part of the camera's axial σ, metres per square metre.
    pub axial_quadratic: f64,
    /// The camera's depth unit, metres (its rounding adds `unit² / 12` to the variance).
    pub depth_unit: f64,
    /// How many σ of a two-pixel difference make the noise margin `m`.
    pub sigmas: f64,
    /// How many pixels away from a pixel the surfaces on either side are looked for.
    pub reach: usize,
    /// How many steps beyond a side's pixel must stay within the margin for it to be on a
    /// surface.
    pub surface_run: usize,
}

/// The noise margin in σ of a two-pixel difference (module docs: 0.27 % of a surface's
/// pairs part by more).
pub const MIXED_PIXEL_SIGMAS: f64 = 3.0;

/// How far the two sides of an edge are looked for, pixels: both pixels at an edge may be
/// mixed, one on each side.
pub const MIXED_PIXEL_REACH: usize = 2;

/// How many steps a side's surface must run within the margin (module docs: one step lets
/// noise on a steeply slanted plane pass for a surface ten times as often).
pub const MIXED_PIXEL_SURFACE_RUN: usize = 2;

impl MixedPixelFilter {
    /// The test for a camera of noise model `noise` (its edge threshold, σ(z) and depth
    /// unit), with [`MIXED_PIXEL_SIGMAS`], [`MIXED_PIXEL_REACH`] and
    /// [`MIXED_PIXEL_SURFACE_RUN`].
    pub fn for_camera(noise: &DepthNoise) -> MixedPixelFilter {
        MixedPixelFilter {
            edge_threshold: noise.edge_threshold,
            axial_base: noise.axial_base,
            axial_quadratic: noise.axial_quadratic,
            depth_unit: noise.depth_unit,
            sigmas: MIXED_PIXEL_SIGMAS,
            reach: MIXED_PIXEL_REACH,
            surface_run: MIXED_PIXEL_SURFACE_RUN,
        }
    }

    /// The variance of one depth reading at `z` metres: the axial noise and the rounding.
    fn variance(&self, z: f64) -> f64 {
        let sigma = self.axial_base + self.axial_quadratic * z * z;
        sigma * sigma + self.depth_unit * self.depth_unit / 12.0
    }

    /// The noise margin `m` of two readings `a` and `b`: `sigmas · √(σ(a)² + σ(b)²)`.
    pub fn margin(&self, a: f64, b: f64) -> f64 {
        self.sigmas * (self.variance(a) + self.variance(b)).sqrt()
    }

    /// The mixed pixels of a row-major depth image `width` pixels wide (metres, `≤ 0` or
    /// non-finite: nothing measured), `true` per mixed pixel. Every pixel is judged on the
    /// image as given, not on one with the pixels before it removed.
    pub fn mixed_pixels(&self, depth: &[f32], width: usize) -> Vec<bool> {
        let mut mixed = vec![false; depth.len()];
        if width == 0 {
            return mixed;
        }
        let height = depth.len() / width;
        let read = |d: f32| {
            if d > 0.0 && d.is_finite() {
                f64::from(d)
            } else {
                0.0
            }
        };
        let mut line = vec![0.0; width.max(height)];
        let mut flags = vec![false; width.max(height)];
        let mut index = LineIndex::default();
        for v in 0..height {
            let row = &mut line[..width];
            for (z, &d) in row.iter_mut().zip(&depth[v * width..(v + 1) * width]) {
                *z = read(d);
            }
            self.mixed_in_line(row, &mut flags[..width], &mut index);
            for (u, &f) in flags[..width].iter().enumerate() {
                mixed[v * width + u] |= f;
            }
        }
        for u in 0..width {
            let column = &mut line[..height];
            for (v, z) in column.iter_mut().enumerate() {
                *z = read(depth[v * width + u]);
            }
            self.mixed_in_line(column, &mut flags[..height], &mut index);
            for (v, &f) in flags[..height].iter().enumerate() {
                mixed[v * width + u] |= f;
            }
        }
        mixed
    }

    /// Marks in `mixed` the mixed pixels of one image line (a row or a column; 0 where
    /// nothing was measured). `index` is scratch space for the line's edge and hole counts.
    fn mixed_in_line(&self, line: &[f64], mixed: &mut [bool], index: &mut LineIndex) {
        mixed.fill(false);
        index.build(line, self.edge_threshold);
        for p in 0..line.len() {
            let z = line[p];
            if z <= 0.0 || !self.near_edge(index, line.len(), p) {
                continue;
            }
            let (Some(a), Some(b)) = (self.side(line, p, false), self.side(line, p, true)) else {
                continue;
            };
            let (za, zb) = (line[a], line[b]);
            let (lo, hi) = if za < zb { (za, zb) } else { (zb, za) };
            let between = z - lo > self.margin(z, lo) && hi - z > self.margin(z, hi);
            mixed[p] = between && self.edge_between(line, a, b);
        }
    }

    /// `true` when an adjacent pair within `reach + 1` pixels of `p` jumps by more than the
    /// edge threshold, or a pixel there is a hole: the cheap test that spares the pixels far
    /// from any edge the rest. Two lookups in the line's running counts, whatever the reach.
    fn near_edge(&self, index: &LineIndex, len: usize, p: usize) -> bool {
        let lo = p.saturating_sub(self.reach + 1);
        let hi = (p + self.reach + 1).min(len - 1);
        index.edges_before[hi] > index.edges_before[lo]
            || index.holes_before[hi + 1] > index.holes_before[lo]
    }

    /// The nearest pixel within `reach` of `p` on the side `after` (larger indices) or
    /// before it that lies on a surface: measured, and the `surface_run` pixels beyond it,
    /// away from `p`, measured and each within the margin of the one before.
    fn side(&self, line: &[f64], p: usize, after: bool) -> Option<usize> {
        let step = |q: usize| -> Option<usize> {
            if after {
                (q + 1 < line.len()).then_some(q + 1)
            } else {
                q.checked_sub(1)
            }
        };
        let mut q = p;
        for _ in 0..self.reach {
            q = step(q)?;
            let zq = line[q];
            if zq <= 0.0 {
                continue;
            }
            let mut last = q;
            let mut on_surface = true;
            for _ in 0..self.surface_run {
                let outer = step(last)?;
                let (zl, zo) = (line[last], line[outer]);
                if !(zo > 0.0 && (zl - zo).abs() <= self.margin(zl, zo)) {
                    on_surface = false;
                    break;
                }
                last = outer;
            }
            if on_surface {
                return Some(q);
            }
        }
        None
    }

    /// `true` when, among the measured pixels from `a` to `b` in order, two consecutive ones
    /// differ by more than the edge threshold per pixel between them.
    fn edge_between(&self, line: &[f64], a: usize, b: usize) -> bool {
        let mut last: Option<usize> = None;
        for q in a..=b {
            if line[q] <= 0.0 {
                continue;
            }
            if let Some(l) = last
                && (line[q] - line[l]).abs() > self.edge_threshold * (q - l) as f64
            {
                return true;
            }
            last = Some(q);
        }
        false
    }
}

/// Running counts along one image line, so that "is there an edge or a hole near this
/// pixel" costs two lookups instead of a scan of the window around every pixel.
#[derive(Debug, Default)]
struct LineIndex {
    /// `edges_before[i]`: how many adjacent measured pairs `(q, q + 1)` with `q < i` jump by
    /// more than the edge threshold.
    edges_before: Vec<u32>,
    /// `holes_before[i]`: how many pixels `q < i` hold no measurement.
    holes_before: Vec<u32>,
}

impl LineIndex {
    /// Counts the edges and holes of `line` (the buffers are reused from line to line).
    fn build(&mut self, line: &[f64], edge_threshold: f64) {
        self.edges_before.clear();
        self.holes_before.clear();
        let (mut edges, mut holes) = (0u32, 0u32);
        self.edges_before.push(0);
        self.holes_before.push(0);
        for (q, &z) in line.iter().enumerate() {
            if z <= 0.0 {
                holes += 1;
            }
            self.holes_before.push(holes);
            if let Some(&next) = line.get(q + 1) {
                if z > 0.0 && next > 0.0 && (z - next).abs() > edge_threshold {
                    edges += 1;
                }
                self.edges_before.push(edges);
            }
        }
    }
}

impl RgbdFrame {
    /// Removes the frame's mixed pixels ([`MixedPixelFilter`]): their depth becomes 0, "no
    /// measurement", as a camera's own filter reports it. Returns how many were removed.
    pub fn remove_mixed_pixels(&mut self, filter: &MixedPixelFilter) -> usize {
        let width = self.intrinsics.width as usize;
        let mixed = filter.mixed_pixels(&self.depth, width);
        let mut removed = 0;
        for (d, m) in self.depth.iter_mut().zip(mixed) {
            if m {
                *d = 0.0;
                removed += 1;
            }
        }
        removed
    }
}
