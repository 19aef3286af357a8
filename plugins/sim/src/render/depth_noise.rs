//! The SR300's depth-measurement model, applied to a rendered (ideal) depth image.
//!
//! In order, per pixel of ideal depth `z` (camera-frame, metres):
//! 1. out of range (`z < min_depth` or `z > max_depth`) reads 0, as the camera reports it;
//! 2. a pixel at a depth discontinuity (a 4-neighbour differs by more than `edge_threshold`,
//!    or sees nothing) drops out with probability `edge_dropout` (structured light fails on
//!    silhouettes, where the projected pattern is torn);
//! 3. any pixel drops out with probability `random_dropout` (independently of the others);
//! 4. axial Gaussian noise with `σ(z) = axial_base + axial_quadratic · z²` is added;
//! 5. the result is quantised to `depth_unit`.
//!
//! The random draws come from the caller's RNG in pixel order, so a seeded RNG gives the
//! same frame every time.

use rand::{Rng, RngExt};
use tightpack_workcell::scene::CameraSpec;

use crate::render::standard_normal::Ziggurat;

/// Measures `ideal` depth (row-major, `width` pixels a row, 0 = nothing seen) through the
/// noise model and range of `camera`.
pub fn measure_depth<R: Rng + ?Sized>(
    ideal: &[f32],
    width: usize,
    camera: &CameraSpec,
    rng: &mut R,
) -> Vec<f32> {
    let noise = &camera.noise;
    let (min_depth, max_depth) = (camera.min_depth as f32, camera.max_depth as f32);
    let (base, quadratic) = (noise.axial_base as f32, noise.axial_quadratic as f32);
    let unit = noise.depth_unit as f32;
    let per_unit = if unit > 0.0 { 1.0 / unit } else { 0.0 };
    let edge_threshold = noise.edge_threshold as f32;
    let height = ideal.len().checked_div(width).unwrap_or(0);

    let mut measured = vec![0.0f32; ideal.len()];
    let edge_dropout = noise.edge_dropout.min(1.0);
    // Flags as wide as the depths they compare, so that the edge test runs on whole vectors.
    let mut edges = vec![0u32; width];
    let ziggurat = Ziggurat::get();
    // One random word per pixel for the axial noise, drawn a row at a time (a bulk fill of
    // the stream is much cheaper than a call per pixel).
    // `fill` draws the bytes `fill_bytes` would and reads them as little-endian words.
    let mut words = vec![0u32; width];
    let mut kept = vec![false; width];
    let mut normals = vec![0.0f32; width];
    let mut rejected: Vec<(usize, u32)> = Vec::with_capacity(width);
    let sigma_on = base > 0.0 || quadratic > 0.0;
    // Every kept depth is below max_depth plus a few σ: if that many units stay below 2²²,
    // rounding can use the shift (exact there), else `round` (a libm call per pixel).
    let shift_rounding = (max_depth + 1.0) * per_unit < 4_194_304.0;
    // Random dropout by geometric skips: the gap to the next dropped pixel of a Bernoulli(p)
    // sequence is geometric, so one draw per dropped pixel replaces one draw per pixel.
    let mut dropout = DropoutGaps::new(noise.random_dropout);
    let mut next_drop = dropout.next_gap(rng);
    for v in 0..height {
        let row_start = v * width;
        let row = &ideal[row_start..row_start + width];
        let above = if v > 0 {
            &ideal[row_start - width..row_start]
        } else {
            row
        };
        let below = if v + 1 < height {
            &ideal[row_start + width..row_start + 2 * width]
        } else {
            row
        };
        let out = &mut measured[row_start..row_start + width];
        rng.fill(&mut words[..]);
        if edge_dropout > 0.0 {
            mark_row_edges(row, above, below, edge_threshold, &mut edges);
        }
        // Which pixels measure: in range (over the whole row), not dropped (random draws in
        // pixel order, at the few pixels that draw: random dropouts and edges in range).
        for (keep, &z) in kept.iter_mut().zip(row) {
            *keep = !((z <= 0.0) | (z < min_depth) | (z > max_depth));
        }
        for u in 0..width {
            let random_drop = row_start + u == next_drop;
            let edge_draw = edge_dropout > 0.0 && edges[u] != 0 && kept[u];
            if !(random_drop || edge_draw) {
                continue;
            }
            if random_drop {
                next_drop = next_drop.saturating_add(1 + dropout.next_gap(rng));
                kept[u] = false;
            } else if rng.random_bool(edge_dropout) {
                kept[u] = false;
            }
        }
        // The axial noise of the kept pixels (0 for the others): the ziggurat's common case
        // for every pixel at once, then its rare rejections in pixel order (they draw).
        if sigma_on {
            // The rejected pixels are noted as they are met (about 1 in 80, so almost every
            // row has some): the second pass visits only them, in pixel order.
            rejected.clear();
            for (u, ((n, &keep), word)) in normals.iter_mut().zip(&kept).zip(&words).enumerate() {
                let bits = *word;
                let (x, inside) = ziggurat.sample_inside(bits);
                *n = if keep { x } else { 0.0 };
                if keep & !inside {
                    rejected.push((u, bits));
                }
            }
            for &(u, bits) in &rejected {
                normals[u] = ziggurat.sample_outside(bits, rng);
            }
        } else {
            normals.fill(0.0);
        }
        // Noise, quantisation and dropout applied over the whole row (vectorised; one loop
        // per way of rounding, so that no libm call is speculated into the fast one).
        let (sigma, keep) = ((base, quadratic), &kept[..]);
        if unit <= 0.0 {
            noisy_row(out, row, &normals, keep, sigma, |m| m);
        } else if shift_rounding {
            noisy_row(out, row, &normals, keep, sigma, |m| {
                round_by_shift(m * per_unit) * unit
            });
        } else {
            noisy_row(out, row, &normals, keep, sigma, |m| {
                (m * per_unit).round() * unit
            });
        }
    }
    measured
}

/// Marks the pixels of `row` at a depth discontinuity: a 4-neighbour sees nothing or
/// differs by more than `threshold`. `above` and `below` are the neighbouring rows (the row
/// itself at the image border, which makes no edge). Written as flag arithmetic over whole
/// rows, which the compiler vectorises.
fn mark_row_edges(row: &[f32], above: &[f32], below: &[f32], threshold: f32, edges: &mut [u32]) {
    let breaks = |a: f32, b: f32| ((a <= 0.0) | (b <= 0.0) | ((a - b).abs() > threshold)) as u32;
    for (((e, &z), &a), &b) in edges.iter_mut().zip(row).zip(above).zip(below) {
        *e = breaks(z, a) | breaks(z, b);
    }
    // Left and right neighbours, compared against the row shifted by one pixel either way.
    let n = row.len();
    if n > 1 {
        for ((e, &z), &r) in edges[..n - 1].iter_mut().zip(&row[..n - 1]).zip(&row[1..]) {
            *e |= breaks(z, r);
        }
        for ((e, &z), &l) in edges[1..].iter_mut().zip(&row[1..]).zip(&row[..n - 1]) {
            *e |= breaks(z, l);
        }
    }
}

/// `out = quantise(z + σ(z)·n)` where kept and positive, else 0, for one row.
fn noisy_row(
    out: &mut [f32],
    row: &[f32],
    normals: &[f32],
    kept: &[bool],
    (base, quadratic): (f32, f32),
    quantise: impl Fn(f32) -> f32,
) {
    for (((o, &z), &n), &keep) in out.iter_mut().zip(row).zip(normals).zip(kept) {
        let m = quantise(z + (base + quadratic * z * z) * n);
        *o = if keep && m > 0.0 { m } else { 0.0 };
    }
}

/// Rounds `x` to the nearest integer (ties to even) for `|x| < 2²²`: adding and removing
/// 1.5 · 2²³ makes the FPU round the fraction away, two additions where baseline x86-64
/// needs a libm call for `round`.
fn round_by_shift(x: f32) -> f32 {
    const SHIFT: f32 = 12_582_912.0;
    (x + SHIFT) - SHIFT
}

/// Gaps between the successes of a Bernoulli(`p`) sequence, drawn as geometric variables.
struct DropoutGaps {
    /// `ln(1 - p)`, or `None` when nothing ever drops out.
    log_keep: Option<f64>,
}

impl DropoutGaps {
    fn new(p: f64) -> Self {
        let log_keep = (p > 0.0).then(|| (1.0 - p.min(1.0)).ln());
        DropoutGaps { log_keep }
    }

    /// The number of kept pixels before the next dropped one (`usize::MAX` for never).
    fn next_gap<R: Rng + ?Sized>(&mut self, rng: &mut R) -> usize {
        match self.log_keep {
            None => usize::MAX,
            Some(l) if l == f64::NEG_INFINITY => 0,
            Some(l) => {
                // U in (0, 1]: ln U / ln(1 - p) is then finite and non-negative.
                let u = 1.0 - rng.random::<f64>();
                let gap = (u.ln() / l).floor();
                if gap >= usize::MAX as f64 {
                    usize::MAX
                } else {
                    gap as usize
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use tightpack_workcell::scene::DepthNoise;
    use tightpack_workcell::{CameraIntrinsics, Pose};

    fn camera(noise: DepthNoise) -> CameraSpec {
        CameraSpec {
            name: "test".into(),
            model: "sr300".into(),
            bin: "source".into(),
            intrinsics: CameraIntrinsics {
                width: 4,
                height: 1,
                fx: 1.0,
                fy: 1.0,
                cx: 0.0,
                cy: 0.0,
            },
            base_from_camera: Pose::identity(),
            min_depth: 0.2,
            max_depth: 1.5,
            noise,
        }
    }

    const QUIET: DepthNoise = DepthNoise {
        axial_base: 0.0,
        axial_quadratic: 0.0,
        edge_dropout: 0.0,
        edge_threshold: 0.01,
        random_dropout: 0.0,
        depth_unit: 0.001,
    };

    /// The depth model as it was written first, a pixel at a time (its random draws in the
    /// same order): the row-wise passes must give the very same frame.
    fn measure_depth_by_pixel<R: Rng + ?Sized>(
        ideal: &[f32],
        width: usize,
        camera: &CameraSpec,
        rng: &mut R,
    ) -> Vec<f32> {
        let noise = &camera.noise;
        let (min_depth, max_depth) = (camera.min_depth as f32, camera.max_depth as f32);
        let (base, quadratic) = (noise.axial_base as f32, noise.axial_quadratic as f32);
        let unit = noise.depth_unit as f32;
        let per_unit = if unit > 0.0 { 1.0 / unit } else { 0.0 };
        let edge_threshold = noise.edge_threshold as f32;
        let height = ideal.len().checked_div(width).unwrap_or(0);

        let mut measured = vec![0.0f32; ideal.len()];
        let edge_dropout = noise.edge_dropout.min(1.0);
        let mut edges = vec![0u32; width];
        let ziggurat = Ziggurat::get();
        // One random word per pixel for the axial noise, drawn a row at a time (a bulk fill of
        // the stream is much cheaper than a call per pixel).
        let mut words = vec![0u8; 4 * width];
        let mut kept = vec![false; width];
        let mut normals = vec![0.0f32; width];
        let sigma_on = base > 0.0 || quadratic > 0.0;
        // Every kept depth is below max_depth plus a few σ: if that many units stay below 2²²,
        // rounding can use the shift (exact there), else `round` (a libm call per pixel).
        let shift_rounding = (max_depth + 1.0) * per_unit < 4_194_304.0;
        // Random dropout by geometric skips: the gap to the next dropped pixel of a Bernoulli(p)
        // sequence is geometric, so one draw per dropped pixel replaces one draw per pixel.
        let mut dropout = DropoutGaps::new(noise.random_dropout);
        let mut next_drop = dropout.next_gap(rng);
        for v in 0..height {
            let row_start = v * width;
            let row = &ideal[row_start..row_start + width];
            let above = if v > 0 {
                &ideal[row_start - width..row_start]
            } else {
                row
            };
            let below = if v + 1 < height {
                &ideal[row_start + width..row_start + 2 * width]
            } else {
                row
            };
            let out = &mut measured[row_start..row_start + width];
            rng.fill_bytes(&mut words);
            if edge_dropout > 0.0 {
                mark_row_edges(row, above, below, edge_threshold, &mut edges);
            }
            // Which pixels measure: in range, not dropped (random draws in pixel order).
            for (u, keep) in kept.iter_mut().enumerate() {
                let random_drop = row_start + u == next_drop;
                if random_drop {
                    next_drop = next_drop.saturating_add(1 + dropout.next_gap(rng));
                }
                let z = row[u];
                *keep = !(z <= 0.0 || z < min_depth || z > max_depth || random_drop)
                    && !(edge_dropout > 0.0 && edges[u] != 0 && rng.random_bool(edge_dropout));
            }
            // The axial noise of the kept pixels, one ziggurat sample each (0 for the others).
            for ((n, &keep), word) in normals.iter_mut().zip(&kept).zip(words.chunks_exact(4)) {
                *n = if keep && sigma_on {
                    let bits = u32::from_le_bytes([word[0], word[1], word[2], word[3]]);
                    ziggurat.sample(bits, rng)
                } else {
                    0.0
                };
            }
            // Noise, quantisation and dropout applied over the whole row (vectorised; one loop
            // per way of rounding, so that no libm call is speculated into the fast one).
            let (sigma, keep) = ((base, quadratic), &kept[..]);
            if unit <= 0.0 {
                noisy_row(out, row, &normals, keep, sigma, |m| m);
            } else if shift_rounding {
                noisy_row(out, row, &normals, keep, sigma, |m| {
                    round_by_shift(m * per_unit) * unit
                });
            } else {
                noisy_row(out, row, &normals, keep, sigma, |m| {
                    (m * per_unit).round() * unit
                });
            }
        }
        measured
    }

    #[test]
    fn the_row_passes_give_the_frame_of_the_pixel_by_pixel_model() {
        let noise = DepthNoise {
            axial_base: 0.001,
            axial_quadratic: 0.002,
            edge_dropout: 0.3,
            edge_threshold: 0.01,
            random_dropout: 0.02,
            depth_unit: 0.000125,
        };
        let mut spec = camera(noise);
        let (width, height) = (97, 61);
        spec.intrinsics.width = width;
        spec.intrinsics.height = height;
        // Steps, holes, out-of-range patches and NaN.
        let ideal: Vec<f32> = (0..width * height)
            .map(|k| {
                let (u, v) = (k % width, k / width);
                match (u / 13 + v / 7) % 5 {
                    0 => 0.0,
                    1 => 0.15,
                    2 => 0.6 + 0.001 * u as f32,
                    3 if u == v => f32::NAN,
                    _ => 0.9 - 0.002 * v as f32,
                }
            })
            .collect();
        for seed in 0..20 {
            for noise in [
                noise,
                DepthNoise {
                    edge_dropout: 0.0,
                    ..noise
                },
                QUIET,
            ] {
                spec.noise = noise;
                let mut a = ChaCha8Rng::seed_from_u64(seed);
                let mut b = ChaCha8Rng::seed_from_u64(seed);
                let rows = measure_depth(&ideal, width as usize, &spec, &mut a);
                let pixels = measure_depth_by_pixel(&ideal, width as usize, &spec, &mut b);
                let bits = |d: &[f32]| d.iter().map(|z| z.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&rows), bits(&pixels), "seed {seed}");
                assert_eq!(a.next_u64(), b.next_u64(), "the same draws, seed {seed}");
            }
        }
    }

    #[test]
    fn rounding_by_shift() {
        for (x, r) in [
            (0.4, 0.0),
            (0.6, 1.0),
            (1.5, 2.0),
            (2.5, 2.0),
            (12000.49, 12000.0),
            (-3.7, -4.0),
        ] {
            assert_eq!(round_by_shift(x), r, "{x}");
        }
    }

    #[test]
    fn range_limits_and_quantisation() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let out = measure_depth(&[0.1, 0.5004, 1.6, 0.0], 4, &camera(QUIET), &mut rng);
        assert_eq!(out[0], 0.0);
        assert!((out[1] - 0.500).abs() < 1e-6);
        assert_eq!(out[2], 0.0);
        assert_eq!(out[3], 0.0);
    }

    #[test]
    fn certain_edge_dropout_removes_only_edge_pixels() {
        let noise = DepthNoise {
            edge_dropout: 1.0,
            ..QUIET
        };
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        // A 4 cm step between pixels 1 and 2.
        let out = measure_depth(&[0.5, 0.5, 0.54, 0.54], 4, &camera(noise), &mut rng);
        assert_eq!(out, vec![0.5, 0.0, 0.0, 0.54]);
    }

    #[test]
    fn random_dropout_has_the_model_rate() {
        let noise = DepthNoise {
            random_dropout: 0.05,
            ..QUIET
        };
        let mut spec = camera(noise);
        spec.intrinsics.width = 100_000;
        let ideal = vec![1.0f32; 100_000];
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let out = measure_depth(&ideal, 100_000, &spec, &mut rng);
        let dropped = out.iter().filter(|&&z| z == 0.0).count() as f64;
        // Binomial(100 000, 0.05): mean 5000, standard deviation 69.
        assert!((dropped - 5000.0).abs() < 350.0, "{dropped} dropped");
    }

    #[test]
    fn axial_noise_has_the_model_sigma() {
        let noise = DepthNoise {
            axial_base: 0.001,
            axial_quadratic: 0.002,
            depth_unit: 0.0,
            ..QUIET
        };
        let mut spec = camera(noise);
        spec.intrinsics.width = 10_000;
        let ideal = vec![1.0f32; 10_000];
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let out = measure_depth(&ideal, 10_000, &spec, &mut rng);
        let n = out.len() as f64;
        let mean = out.iter().map(|&z| f64::from(z)).sum::<f64>() / n;
        let var = out
            .iter()
            .map(|&z| (f64::from(z) - mean).powi(2))
            .sum::<f64>()
            / n;
        // σ(1 m) = 3 mm; 10 000 samples give the standard deviation to about 1 %.
        assert!((mean - 1.0).abs() < 1e-4, "mean {mean}");
        assert!((var.sqrt() - 0.003).abs() < 0.0001, "sigma {}", var.sqrt());
    }
}
