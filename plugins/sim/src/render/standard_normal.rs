//! Standard normal samples in `f32` by the ziggurat method (Marsaglia & Tsang, "The Ziggurat
//! Method for Generating Random Variables", J. Stat. Software 5(8), 2000), from one 32-bit
//! draw per sample in the common case.
//!
//! Why not `rand_distr::StandardNormal`: it samples `f64` from a 64-bit draw; the depth noise
//! needs `f32` for every pixel of every frame, and the random stream is a large part of a
//! frame's time, so half the random bits per sample matters here.

use std::sync::OnceLock;

use rand::Rng;

/// Number of layers of the ziggurat.
const LAYERS: usize = 128;
/// The start of the tail, for 128 layers (Marsaglia & Tsang).
const TAIL_START: f64 = 3.442_619_855_899;
/// The area of every layer, for 128 layers (Marsaglia & Tsang).
const LAYER_AREA: f64 = 9.912_563_035_262_17e-3;

/// The ziggurat's tables: layer edges `x[0] > x[1] = r > … > x[128] = 0` and the density
/// `f(x[i]) = exp(-x[i]²/2)` at them.
pub struct Ziggurat {
    x: [f32; LAYERS + 1],
    f: [f32; LAYERS + 1],
}

impl Ziggurat {
    /// The tables (computed once).
    pub fn get() -> &'static Ziggurat {
        static TABLES: OnceLock<Ziggurat> = OnceLock::new();
        TABLES.get_or_init(|| {
            let pdf = |x: f64| (-0.5 * x * x).exp();
            let mut x = [0.0f64; LAYERS + 1];
            // The base strip (rectangle plus tail) has the area of a layer: its rectangle is
            // LAYER_AREA / f(r) wide.
            x[0] = LAYER_AREA / pdf(TAIL_START);
            x[1] = TAIL_START;
            for i in 1..LAYERS - 1 {
                // Layer i spans [0, x[i]] × [f(x[i]), f(x[i+1])] with area LAYER_AREA.
                x[i + 1] = (-2.0 * (LAYER_AREA / x[i] + pdf(x[i])).ln()).sqrt();
            }
            x[LAYERS] = 0.0;
            Ziggurat {
                x: x.map(|v| v as f32),
                f: x.map(|v| pdf(v) as f32),
            }
        })
    }

    /// One standard normal sample (mean 0, variance 1) starting from the random word `bits`;
    /// the rare rejections draw further words from `rng`. (The depth model takes the two
    /// cases apart, a row at a time; this is their composition, for tests.)
    #[cfg(test)]
    pub fn sample<R: Rng + ?Sized>(&self, bits: u32, rng: &mut R) -> f32 {
        match self.sample_inside(bits) {
            (x, true) => x,
            _ => self.sample_outside(bits, rng),
        }
    }

    /// The common case of [`Ziggurat::sample`] alone, without branches: the sample and `true`
    /// when `bits` falls in the part of its layer wholly under the curve (98.8 % of words);
    /// otherwise `false` (and a meaningless value), and the sample is
    /// [`Ziggurat::sample_outside`]`(bits, rng)`.
    #[inline]
    pub fn sample_inside(&self, bits: u32) -> (f32, bool) {
        let i = (bits & 0x7f) as usize;
        // 24 uniform bits: u in [0, 1).
        let x = (bits >> 8) as f32 * (1.0 / 16_777_216.0) * self.x[i];
        // Bit 7 is the sign: negation flips the float's sign bit, here without a branch.
        let signed = f32::from_bits(x.to_bits() ^ ((bits & 0x80) << 24));
        (signed, x < self.x[i + 1])
    }

    /// [`Ziggurat::sample`] for a word outside the common case, out of line: the tail, the
    /// wedges and the retries, which draw further words from `rng`.
    #[cold]
    #[inline(never)]
    pub fn sample_outside<R: Rng + ?Sized>(&self, mut bits: u32, rng: &mut R) -> f32 {
        loop {
            let i = (bits & 0x7f) as usize;
            let x = (bits >> 8) as f32 * (1.0 / 16_777_216.0) * self.x[i];
            let accepted = if x < self.x[i + 1] {
                Some(x)
            } else if i == 0 {
                Some(tail(rng))
            } else {
                // The wedge between that part and the curve: accept under the density.
                let y = self.f[i] + uniform(rng) * (self.f[i + 1] - self.f[i]);
                (y < (-0.5 * x * x).exp()).then_some(x)
            };
            if let Some(x) = accepted {
                return if bits & 0x80 != 0 { -x } else { x };
            }
            bits = rng.next_u32();
        }
    }
}

/// One standard normal sample (mean 0, variance 1) from `rng`.
#[cfg(test)]
pub fn standard_normal<R: Rng + ?Sized>(rng: &mut R) -> f32 {
    let bits = rng.next_u32();
    Ziggurat::get().sample(bits, rng)
}

/// A sample of the normal tail beyond `TAIL_START` (Marsaglia's method).
fn tail<R: Rng + ?Sized>(rng: &mut R) -> f32 {
    loop {
        let x = -(1.0 - f64::from(uniform(rng))).ln() / TAIL_START;
        let y = -(1.0 - f64::from(uniform(rng))).ln();
        if 2.0 * y > x * x {
            return (TAIL_START + x) as f32;
        }
    }
}

/// A uniform sample in `[0, 1)` from 24 random bits.
fn uniform<R: Rng + ?Sized>(rng: &mut R) -> f32 {
    (rng.next_u32() >> 8) as f32 * (1.0 / 16_777_216.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn the_layers_close_at_zero() {
        // The recursion must land on x = 0 at the top layer: the last computed edge is small.
        let t = Ziggurat::get();
        assert!(
            t.x[LAYERS - 1] > 0.0 && t.x[LAYERS - 1] < 0.3,
            "{}",
            t.x[LAYERS - 1]
        );
        assert!(t.x.windows(2).all(|w| w[0] > w[1]));
    }

    #[test]
    fn samples_have_the_normal_moments_and_tails() {
        let mut rng = ChaCha8Rng::seed_from_u64(42);
        let n = 400_000;
        let samples: Vec<f64> = (0..n)
            .map(|_| f64::from(standard_normal(&mut rng)))
            .collect();
        let mean = samples.iter().sum::<f64>() / n as f64;
        let var = samples.iter().map(|s| (s - mean).powi(2)).sum::<f64>() / n as f64;
        let kurtosis =
            samples.iter().map(|s| (s - mean).powi(4)).sum::<f64>() / n as f64 / var.powi(2);
        assert!(mean.abs() < 0.01, "mean {mean}");
        assert!((var - 1.0).abs() < 0.01, "variance {var}");
        assert!((kurtosis - 3.0).abs() < 0.05, "kurtosis {kurtosis}");
        // P(|X| > 1) = 0.3173, P(|X| > 2) = 0.0455, P(|X| > 3) = 0.0027, P(|X| > 3.5) = 4.65e-4.
        for (k, p) in [(1.0, 0.3173), (2.0, 0.0455), (3.0, 0.0027), (3.5, 4.65e-4)] {
            let fraction = samples.iter().filter(|s| s.abs() > k).count() as f64 / n as f64;
            let sd = (p * (1.0 - p) / n as f64).sqrt();
            assert!(
                (fraction - p).abs() < 5.0 * sd,
                "P(|X| > {k}) = {fraction}, expected {p}"
            );
        }
    }
}
