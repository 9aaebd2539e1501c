//! How many leading singular vectors a block keeps (rsst.md's l rules).

use super::params::LRule;

/// Number of leading vectors to keep for descending singular values `sigma` (len = rank ≥ 1).
pub(crate) fn choose_l(sigma: &[f64], rule: LRule, l_max: Option<usize>) -> usize {
    let r = sigma.len();
    let l = match rule {
        LRule::Tangent => {
            // Slope of the normalised cumulative curve falls below 1 exactly where σ_k < mean(σ).
            let mean = sigma.iter().sum::<f64>() / r as f64;
            let cut = mean * (1.0 - 1e-12);
            sigma.iter().filter(|&&s| s >= cut).count()
        }
        LRule::Energy => {
            let total: f64 = sigma.iter().sum();
            let mut acc = 0.0;
            let mut l = r;
            for (k, s) in sigma.iter().enumerate() {
                acc += s;
                if acc / total > 0.95 {
                    l = k + 1;
                    break;
                }
            }
            l
        }
        LRule::Gap => {
            let mut best = 0usize;
            let mut best_drop = f64::NEG_INFINITY;
            for k in 0..r.saturating_sub(1) {
                let drop = sigma[k] - sigma[k + 1];
                if drop > best_drop {
                    best_drop = drop;
                    best = k;
                }
            }
            best + 1
        }
        LRule::Fixed(l) => l,
    };
    let l = l.clamp(1, r);
    match l_max {
        Some(m) => l.min(m).max(1),
        None => l,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tangent_keeps_values_at_or_above_the_mean() {
        assert_eq!(choose_l(&[4.0, 3.0, 1.0, 0.0], LRule::Tangent, None), 2);
        assert_eq!(choose_l(&[1.0, 1.0, 1.0], LRule::Tangent, None), 3);
        assert_eq!(choose_l(&[4.0, 3.0, 1.0, 0.0], LRule::Tangent, Some(1)), 1);
    }

    #[test]
    fn energy_and_gap_rules() {
        assert_eq!(choose_l(&[10.0, 0.4, 0.3, 0.3], LRule::Energy, None), 3);
        assert_eq!(choose_l(&[10.0, 0.2, 0.1, 0.1], LRule::Energy, None), 1);
        assert_eq!(choose_l(&[5.0, 4.9, 1.0, 0.9], LRule::Gap, None), 2);
        assert_eq!(choose_l(&[5.0], LRule::Gap, None), 1);
        assert_eq!(choose_l(&[5.0, 1.0], LRule::Fixed(9), None), 2);
    }
}
