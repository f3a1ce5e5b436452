//! The statistics of a sweep: mean, standard deviation and a 95% confidence
//! interval from Student's t distribution, of samples and of paired
//! differences.

use serde::{Deserialize, Serialize};

/// The confidence level of every interval.
pub const CONFIDENCE: f64 = 0.95;

/// Mean, spread and 95% confidence interval of a sample.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Estimate {
    /// Sample size.
    pub n: usize,
    /// Sample mean (None for an empty sample).
    pub mean: Option<f64>,
    /// Sample standard deviation, n - 1 in the denominator (None below 2 samples).
    pub sd: Option<f64>,
    /// Lower end of the 95% interval of the mean (None below 2 samples).
    pub lo: Option<f64>,
    /// Upper end of the 95% interval of the mean (None below 2 samples).
    pub hi: Option<f64>,
}

impl Estimate {
    /// The estimate of the samples `xs` (summed in the order given).
    pub fn of(xs: &[f64]) -> Estimate {
        let n = xs.len();
        if n == 0 {
            return Estimate { n, mean: None, sd: None, lo: None, hi: None };
        }
        let mean = xs.iter().sum::<f64>() / n as f64;
        if n < 2 {
            return Estimate { n, mean: Some(mean), sd: None, lo: None, hi: None };
        }
        let var = xs.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1) as f64;
        let sd = libm::sqrt(var);
        let half = t_quantile(0.5 + CONFIDENCE / 2.0, (n - 1) as f64) * sd / libm::sqrt(n as f64);
        Estimate { n, mean: Some(mean), sd: Some(sd), lo: Some(mean - half), hi: Some(mean + half) }
    }

    /// Which side of zero the interval lies on: a difference `a - b` is
    /// "lower" when the whole interval is below 0, "higher" when above, and
    /// "no clear difference" when it contains 0.
    pub fn verdict(&self) -> Verdict {
        match (self.lo, self.hi) {
            (Some(_), Some(hi)) if hi < 0.0 => Verdict::Lower,
            (Some(lo), Some(_)) if lo > 0.0 => Verdict::Higher,
            (Some(_), Some(_)) => Verdict::NoClearDifference,
            _ => Verdict::TooFewPairs,
        }
    }
}

/// Which way a paired difference falls at 95% confidence.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// The whole interval is below zero.
    Lower,
    /// The whole interval is above zero.
    Higher,
    /// The interval contains zero.
    NoClearDifference,
    /// Fewer than two pairs: no interval.
    TooFewPairs,
}

impl Verdict {
    /// The verdict in words.
    pub fn words(self) -> &'static str {
        match self {
            Verdict::Lower => "lower",
            Verdict::Higher => "higher",
            Verdict::NoClearDifference => "no clear difference",
            Verdict::TooFewPairs => "too few pairs",
        }
    }
}

/// ln Γ(x) for x > 0.
fn ln_gamma(x: f64) -> f64 {
    libm::lgamma(x)
}

/// Continued fraction of the regularized incomplete beta function (modified
/// Lentz's method; Press et al., Numerical Recipes, §6.4).
fn beta_continued_fraction(a: f64, b: f64, x: f64) -> f64 {
    const TINY: f64 = 1e-300;
    let floor = |v: f64| if v.abs() < TINY { TINY } else { v };
    let (qab, qap, qam) = (a + b, a + 1.0, a - 1.0);
    let mut c = 1.0;
    let mut d = 1.0 / floor(1.0 - qab * x / qap);
    let mut h = d;
    // One Lentz step with the fraction's next coefficient: the factor it puts on h.
    let mut step = |aa: f64| {
        d = 1.0 / floor(1.0 + aa * d);
        c = floor(1.0 + aa / c);
        d * c
    };
    for m in 1..=300 {
        let m = m as f64;
        let m2 = 2.0 * m;
        // The even and the odd coefficient of the m-th pair.
        h *= step(m * (b - m) * x / ((qam + m2) * (a + m2)));
        let del = step(-(a + m) * (qab + m) * x / ((a + m2) * (qap + m2)));
        h *= del;
        if (del - 1.0).abs() < 1e-15 {
            break;
        }
    }
    h
}

/// The regularized incomplete beta function I_x(a, b), 0 <= x <= 1.
fn incomplete_beta(a: f64, b: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let ln_front = ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * libm::log(x) + b * libm::log(1.0 - x);
    let front = libm::exp(ln_front);
    if x < (a + 1.0) / (a + b + 2.0) {
        front * beta_continued_fraction(a, b, x) / a
    } else {
        1.0 - front * beta_continued_fraction(b, a, 1.0 - x) / b
    }
}

/// P(T <= t) for Student's t with `df` degrees of freedom.
pub fn t_cdf(t: f64, df: f64) -> f64 {
    let tail = 0.5 * incomplete_beta(df / 2.0, 0.5, df / (df + t * t));
    if t >= 0.0 {
        1.0 - tail
    } else {
        tail
    }
}

/// The `p` quantile of Student's t with `df` degrees of freedom (0.5 < p < 1),
/// by bisection on [`t_cdf`] to the last bits.
pub fn t_quantile(p: f64, df: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, 1.0);
    while t_cdf(hi, df) < p && hi < 1e12 {
        lo = hi;
        hi *= 2.0;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid == lo || mid == hi {
            break;
        }
        if t_cdf(mid, df) < p {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn t_quantiles_match_the_tables() {
        // Two-sided 95% critical values (any statistics table).
        for (df, want) in
            [(1.0, 12.7062), (2.0, 4.3027), (4.0, 2.7764), (9.0, 2.2622), (29.0, 2.0452), (99.0, 1.9842), (1e7, 1.9600)]
        {
            let t = t_quantile(0.975, df);
            assert!((t - want).abs() < 5e-5, "df {df}: {t} vs {want}");
        }
    }

    #[test]
    fn t_cdf_is_symmetric_and_a_half_at_zero() {
        assert!((t_cdf(0.0, 5.0) - 0.5).abs() < 1e-15);
        for t in [0.3, 1.0, 2.5, 10.0] {
            assert!((t_cdf(t, 7.0) + t_cdf(-t, 7.0) - 1.0).abs() < 1e-14);
        }
    }

    #[test]
    fn estimate_of_a_small_sample_by_hand() {
        // 2, 4, 4, 4, 5, 5, 7, 9: mean 5, sample variance 32/7.
        let e = Estimate::of(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]);
        assert_eq!(e.n, 8);
        assert_eq!(e.mean, Some(5.0));
        let sd = (32.0f64 / 7.0).sqrt();
        assert!((e.sd.unwrap() - sd).abs() < 1e-12);
        // t(0.975, 7) = 2.36462.
        let half = 2.364624 * sd / 8f64.sqrt();
        assert!((e.hi.unwrap() - 5.0 - half).abs() < 1e-5, "{e:?}");
        assert!((5.0 - e.lo.unwrap() - half).abs() < 1e-5, "{e:?}");
        assert_eq!(e.verdict(), Verdict::Higher);
    }

    #[test]
    fn too_small_samples_have_no_interval() {
        assert_eq!(Estimate::of(&[]).mean, None);
        let one = Estimate::of(&[3.0]);
        assert_eq!((one.mean, one.lo, one.verdict()), (Some(3.0), None, Verdict::TooFewPairs));
        assert_eq!(Estimate::of(&[-1.0, 1.0]).verdict(), Verdict::NoClearDifference);
    }
}
