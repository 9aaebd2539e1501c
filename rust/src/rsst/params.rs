//! RSST options: every choice of `shared/docs/rsst.md` with a name, its parsing and validation.

use crate::error::{Error, Result};

/// How many leading singular vectors a block keeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LRule {
    /// l = #{k : σ_k ≥ mean(σ)}: the paper's "tangent of the accumulated sum below π/4" (default).
    Tangent,
    /// The first k with cumsum(σ)/Σσ > 0.95 (MC2 `rsst.m`).
    Energy,
    /// The k before the largest drop σ_k − σ_{k+1}.
    Gap,
    /// A fixed l (clamped to the block's rank).
    Fixed(usize),
}

/// How the angle between a future vector and the past subspace becomes a score.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ScoreKind {
    /// 1 − cos θ (default).
    Cos,
    /// 1 − cos² θ.
    Cos2,
    /// θ / (π/2).
    Angle,
}

/// Weights of the per-vector scores in the preliminary score.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Weights {
    /// Eigenvalues of Hf·Hfᵀ, i.e. σ² (default; paper eq. 15).
    Eig,
    /// Singular values σ.
    Sv,
    /// All ones.
    Uniform,
}

/// The noise filter of paper eq. (16).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NoiseFilter {
    /// Scale by |Δmean|^e_μ·|Δspread|^e_σ of the input around t (default).
    Signal,
    /// The same form on the preliminary score series (MC2 `rsstpost.m`).
    Score,
    /// No filter.
    None,
}

/// The spread statistic used by the noise filter.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Spread {
    /// Standard deviation, ddof 0 (default).
    Std,
    /// Variance, ddof 0.
    Var,
}

/// Final normalisation of the filtered score.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Normalize {
    /// Divide by the global maximum (default; output in [0, 1]).
    Global,
    /// Divide by a centred running maximum over ±(n_r + n_c) samples (usable in a stream).
    Local,
    /// Raw filtered score.
    None,
}

/// How each block's leading subspace is found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// A full eigendecomposition per block (default; the definition of rsst.md).
    Exact,
    /// Approximate: the scores the noise filter keeps below 1 % of the maximum are skipped
    /// (`skip.rs`; within 0.01 of exact); blocks up to 40 × 40 are decomposed exactly,
    /// larger ones by warm-started subspace iteration keeping `rank` vectors (`fast.rs`,
    /// ≈ 1e-3 more).
    Fast {
        /// Basis size q (clamped to the block rank).
        rank: usize,
    },
}

impl Method {
    /// Parses `exact | fast`; `fast_rank` (default 4) only with `fast`.
    pub fn parse(s: &str, fast_rank: Option<usize>) -> Result<Self> {
        match (s, fast_rank) {
            ("exact", None) => Ok(Method::Exact),
            ("exact", Some(_)) => Err(Error::invalid("fast_rank is only used with method='fast'")),
            ("fast", r) => {
                let rank = r.unwrap_or(4);
                if rank < 1 {
                    return Err(Error::invalid(format!(
                        "fast_rank must be >= 1, got {rank}"
                    )));
                }
                Ok(Method::Fast { rank })
            }
            _ => Err(unknown("method", s, &["exact", "fast"])),
        }
    }
}

/// All RSST parameters. Build with [`RsstParams::new`] and the `with_*`/field setters, then
/// [`RsstParams::validate`]; every public entry point validates before computing.
#[derive(Debug, Clone, PartialEq)]
pub struct RsstParams {
    /// Window length (rows of each Hankel block), ≥ 2.
    pub n_r: usize,
    /// Number of windows (columns of each Hankel block), ≥ 1.
    pub n_c: usize,
    /// Gap between t and the first future window (0 = MC2; negative lets past and future overlap).
    pub g: isize,
    /// Rule for the number of singular vectors kept.
    pub l_rule: LRule,
    /// Optional cap on l.
    pub l_max: Option<usize>,
    /// Per-vector score.
    pub score: ScoreKind,
    /// Per-vector weights.
    pub weights: Weights,
    /// Noise filter.
    pub noise_filter: NoiseFilter,
    /// Exponent of |μ_f − μ_p| in the noise filter.
    pub e_mu: f64,
    /// Exponent of |s_f − s_p| in the noise filter.
    pub e_sigma: f64,
    /// Spread statistic of the noise filter.
    pub spread: Spread,
    /// Normalisation.
    pub normalize: Normalize,
    /// Exact or fast (approximate) block decomposition.
    pub method: Method,
}

impl RsstParams {
    /// The defaults of rsst.md for a given window size.
    pub fn new(n_r: usize, n_c: usize) -> Self {
        RsstParams {
            n_r,
            n_c,
            g: 0,
            l_rule: LRule::Tangent,
            l_max: None,
            score: ScoreKind::Cos,
            weights: Weights::Eig,
            noise_filter: NoiseFilter::Signal,
            e_mu: 1.0,
            e_sigma: 1.0,
            spread: Spread::Std,
            normalize: Normalize::Global,
            method: Method::Exact,
        }
    }

    /// Sets the noise filter together with its default exponents (signal: 1, 1; score: 1.5, 0).
    pub fn with_noise_filter(mut self, f: NoiseFilter) -> Self {
        self.noise_filter = f;
        let (e_mu, e_sigma) = default_exponents(f);
        self.e_mu = e_mu;
        self.e_sigma = e_sigma;
        self
    }

    /// Rows + columns − 1: the number of samples one Hankel block covers.
    pub fn block_span(&self) -> usize {
        self.n_r + self.n_c - 1
    }

    /// The smallest series length that has at least one scored time step.
    pub fn min_len(&self) -> usize {
        // 2·span + g ≥ span + 1 ≥ 2 because g ≥ 1 − span (validated).
        (2 * self.block_span() as isize + self.g).max(1) as usize
    }

    /// Scored time steps `t_min..=t_max` for a series of length `n`, or `None` if too short.
    pub fn scored_range(&self, n: usize) -> Option<(usize, usize)> {
        let span = self.block_span() as isize;
        let t_min = span;
        let t_max = n as isize - span + 1 - self.g - 1;
        // t_max = N − n_r − n_c + 1 − g  (rsst.md), written with span = n_r + n_c − 1.
        (t_max >= t_min).then_some((t_min as usize, t_max as usize))
    }

    /// Checks every parameter; the message says what is allowed.
    pub fn validate(&self) -> Result<()> {
        if self.n_r < 2 {
            return Err(Error::invalid(format!(
                "n_r must be >= 2, got {}",
                self.n_r
            )));
        }
        if self.n_c < 1 {
            return Err(Error::invalid(format!(
                "n_c must be >= 1, got {}",
                self.n_c
            )));
        }
        if self.n_r > 4096 || self.n_c > 4096 {
            return Err(Error::invalid(format!(
                "n_r and n_c must be <= 4096, got n_r={}, n_c={}",
                self.n_r, self.n_c
            )));
        }
        let g_min = 1 - self.block_span() as isize;
        if self.g < g_min {
            return Err(Error::invalid(format!(
                "g must be >= -(n_r + n_c - 2) = {g_min} (the future block must start after the past block), got {}",
                self.g
            )));
        }
        if let LRule::Fixed(l) = self.l_rule {
            if l < 1 {
                return Err(Error::invalid(format!("l_fixed must be >= 1, got {l}")));
            }
        }
        if let Some(m) = self.l_max {
            if m < 1 {
                return Err(Error::invalid(format!(
                    "l_max must be >= 1 (or None), got {m}"
                )));
            }
        }
        for (name, e) in [("e_mu", self.e_mu), ("e_sigma", self.e_sigma)] {
            if !(e.is_finite() && e >= 0.0) {
                return Err(Error::invalid(format!(
                    "{name} must be finite and >= 0, got {e}"
                )));
            }
        }
        Ok(())
    }
}

/// The noise filter's default exponents (e_μ, e_σ).
pub fn default_exponents(f: NoiseFilter) -> (f64, f64) {
    match f {
        NoiseFilter::Signal | NoiseFilter::None => (1.0, 1.0),
        NoiseFilter::Score => (1.5, 0.0),
    }
}

fn unknown(option: &str, got: &str, allowed: &[&str]) -> Error {
    Error::invalid(format!(
        "unknown {option} '{got}'; allowed: {}",
        allowed
            .iter()
            .map(|a| format!("'{a}'"))
            .collect::<Vec<_>>()
            .join(", ")
    ))
}

impl LRule {
    /// Parses `tangent | energy | gap | fixed`; `fixed` needs `l_fixed`, the others forbid it.
    pub fn parse(s: &str, l_fixed: Option<usize>) -> Result<Self> {
        let rule = match s {
            "tangent" => LRule::Tangent,
            "energy" => LRule::Energy,
            "gap" => LRule::Gap,
            "fixed" => match l_fixed {
                Some(l) => LRule::Fixed(l),
                None => {
                    return Err(Error::invalid(
                        "l_rule='fixed' needs l_fixed (an integer >= 1)",
                    ))
                }
            },
            _ => return Err(unknown("l_rule", s, &["tangent", "energy", "gap", "fixed"])),
        };
        if l_fixed.is_some() && !matches!(rule, LRule::Fixed(_)) {
            return Err(Error::invalid(format!(
                "l_fixed is only used with l_rule='fixed', got l_rule='{s}'"
            )));
        }
        Ok(rule)
    }
}

impl ScoreKind {
    /// Parses `cos | cos2 | angle`.
    pub fn parse(s: &str) -> Result<Self> {
        match s {
            "cos" => Ok(ScoreKind::Cos),
            "cos2" => Ok(ScoreKind::Cos2),
            "angle" => Ok(ScoreKind::Angle),
            _ => Err(unknown("score", s, &["cos", "cos2", "angle"])),
        }
    }
}

impl Weights {
    /// Parses `eig | sv | uniform`.
    pub fn parse(s: &str) -> Result<Self> {
        match s {
            "eig" => Ok(Weights::Eig),
            "sv" => Ok(Weights::Sv),
            "uniform" => Ok(Weights::Uniform),
            _ => Err(unknown("weights", s, &["eig", "sv", "uniform"])),
        }
    }
}

impl NoiseFilter {
    /// Parses `signal | score | none`.
    pub fn parse(s: &str) -> Result<Self> {
        match s {
            "signal" => Ok(NoiseFilter::Signal),
            "score" => Ok(NoiseFilter::Score),
            "none" => Ok(NoiseFilter::None),
            _ => Err(unknown("noise_filter", s, &["signal", "score", "none"])),
        }
    }
}

impl Spread {
    /// Parses `std | var`.
    pub fn parse(s: &str) -> Result<Self> {
        match s {
            "std" => Ok(Spread::Std),
            "var" => Ok(Spread::Var),
            _ => Err(unknown("spread", s, &["std", "var"])),
        }
    }
}

impl Normalize {
    /// Parses `global | local | none`.
    pub fn parse(s: &str) -> Result<Self> {
        match s {
            "global" => Ok(Normalize::Global),
            "local" => Ok(Normalize::Local),
            "none" => Ok(Normalize::None),
            _ => Err(unknown("normalize", s, &["global", "local", "none"])),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scored_range_matches_rsst_md() {
        let p = RsstParams::new(3, 2); // span 4
        assert_eq!(p.min_len(), 8);
        assert_eq!(p.scored_range(7), None);
        assert_eq!(p.scored_range(8), Some((4, 4)));
        assert_eq!(p.scored_range(20), Some((4, 16)));
    }

    #[test]
    fn validation_messages_name_the_parameter() {
        let e = RsstParams::new(1, 3).validate().unwrap_err();
        assert!(e.to_string().contains("n_r"));
        let mut p = RsstParams::new(4, 4);
        p.g = -7;
        assert!(p.validate().unwrap_err().to_string().contains("g must"));
        p.g = -6;
        assert!(p.validate().is_ok());
    }

    #[test]
    fn parsing_rejects_unknown_names() {
        assert!(ScoreKind::parse("cosine").is_err());
        assert!(LRule::parse("fixed", None).is_err());
        assert!(LRule::parse("tangent", Some(2)).is_err());
        assert_eq!(LRule::parse("fixed", Some(2)), Ok(LRule::Fixed(2)));
    }
}
