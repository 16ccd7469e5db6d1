//! Fuzzy control and behaviour fusion (the notes' hierarchical fuzzy control of a robot):
//! linguistic variables with membership functions, rule bases written as the notes write them
//! — `IF (SL85 IS HIGH) AND (SL45 IS VL) THEN (Speed IS LOW) AND (Steer IS PM)` — evaluated by
//! Mamdani's min–max inference with centroid defuzzification, and the fusion of two rule bases'
//! outputs by a context weight `K` that a third rule base computes:
//! `Speed = Speed_LCA · K + Speed_SA · (1 − K)`.

use crate::error::{Error, Result};

/// A membership function `μ(x) ∈ [0, 1]` (x in the variable's units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Membership {
    /// 0 at `a`, 1 at `b`, 0 at `c` (`a ≤ b ≤ c`).
    Triangle(f64, f64, f64),
    /// 0 at `a`, 1 on `[b, c]`, 0 at `d` (`a ≤ b ≤ c ≤ d`).
    Trapezoid(f64, f64, f64, f64),
    /// `exp(−(x − mean)² / (2σ²))` (σ > 0).
    Gaussian {
        /// The centre.
        mean: f64,
        /// The width.
        sigma: f64,
    },
}

impl Membership {
    /// `μ(x)`.
    pub fn degree(&self, x: f64) -> f64 {
        let ramp = |x: f64, lo: f64, hi: f64| {
            if hi > lo {
                ((x - lo) / (hi - lo)).clamp(0.0, 1.0)
            } else if x >= hi {
                1.0
            } else {
                0.0
            }
        };
        match *self {
            Membership::Triangle(a, b, c) => ramp(x, a, b).min(1.0 - ramp_down(x, b, c)),
            Membership::Trapezoid(a, b, c, d) => ramp(x, a, b).min(1.0 - ramp_down(x, c, d)),
            Membership::Gaussian { mean, sigma } => {
                (-(x - mean).powi(2) / (2.0 * sigma * sigma)).exp()
            }
        }
    }

    fn check(&self, what: &str) -> Result<()> {
        let values: &[f64] = match self {
            Membership::Triangle(a, b, c) => &[*a, *b, *c],
            Membership::Trapezoid(a, b, c, d) => &[*a, *b, *c, *d],
            Membership::Gaussian { mean, sigma } => {
                if !(mean.is_finite() && sigma.is_finite() && *sigma > 0.0) {
                    return Err(Error::Invalid {
                        what: what.into(),
                        reason: format!(
                            "a Gaussian needs a finite mean and σ > 0, got {mean}, {sigma}"
                        ),
                    });
                }
                return Ok(());
            }
        };
        if values.iter().any(|v| !v.is_finite()) || values.windows(2).any(|w| w[0] > w[1]) {
            return Err(Error::Invalid {
                what: what.into(),
                reason: format!("corners must be finite and non-decreasing, got {values:?}"),
            });
        }
        Ok(())
    }
}

/// 0 up to `lo`, rising to 1 at `hi` — the falling side of a triangle or trapezoid, as `1 − μ`
/// (a vertical side when `lo = hi`: 1 − μ is 0 up to and at `hi`).
fn ramp_down(x: f64, lo: f64, hi: f64) -> f64 {
    if hi > lo {
        ((x - lo) / (hi - lo)).clamp(0.0, 1.0)
    } else if x > hi {
        1.0
    } else {
        0.0
    }
}

/// A linguistic variable: a name, a range and named terms.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    name: String,
    lower: f64,
    upper: f64,
    terms: Vec<(String, Membership)>,
    default: f64,
}

impl Variable {
    /// A variable over `[lower, upper]` without terms; as an output, it takes the middle of its
    /// range when no rule fires (see [`with_default`](Self::with_default)).
    ///
    /// # Errors
    /// [`Error::Invalid`] for an empty name or a range that is not finite with lower < upper.
    pub fn new(name: &str, lower: f64, upper: f64) -> Result<Self> {
        if name.is_empty() || name.contains(|c: char| c.is_whitespace() || c == '(' || c == ')') {
            return Err(Error::Invalid {
                what: "variable name".into(),
                reason: format!("needs a word without spaces or parentheses, got {name:?}"),
            });
        }
        if !(lower.is_finite() && upper.is_finite() && lower < upper) {
            return Err(Error::Invalid {
                what: format!("range of {name}"),
                reason: format!("needs finite lower < upper, got [{lower}, {upper}]"),
            });
        }
        Ok(Variable {
            name: name.into(),
            lower,
            upper,
            terms: Vec::new(),
            default: 0.5 * (lower + upper),
        })
    }

    /// Adds the term `name` with membership `mu`.
    ///
    /// # Errors
    /// [`Error::Invalid`] for a bad name, a repeated term or a bad membership function.
    pub fn term(mut self, name: &str, mu: Membership) -> Result<Self> {
        if name.is_empty() || name.contains(|c: char| c.is_whitespace() || c == '(' || c == ')') {
            return Err(Error::Invalid {
                what: format!("term of {}", self.name),
                reason: format!("needs a word without spaces or parentheses, got {name:?}"),
            });
        }
        if self.terms.iter().any(|(n, _)| n == name) {
            return Err(Error::Invalid {
                what: format!("term {name} of {}", self.name),
                reason: "is defined twice".into(),
            });
        }
        mu.check(&format!("term {name} of {}", self.name))?;
        self.terms.push((name.into(), mu));
        Ok(self)
    }

    /// The output value when no rule fires (must lie in the range).
    ///
    /// # Errors
    /// [`Error::Invalid`] outside the range.
    pub fn with_default(mut self, value: f64) -> Result<Self> {
        if !(value >= self.lower && value <= self.upper) {
            return Err(Error::Invalid {
                what: format!("default of {}", self.name),
                reason: format!("must lie in [{}, {}], got {value}", self.lower, self.upper),
            });
        }
        self.default = value;
        Ok(self)
    }

    /// Its name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The degree of term `k` at `x` (x clamped into the range).
    fn degree(&self, k: usize, x: f64) -> f64 {
        self.terms[k].1.degree(x.clamp(self.lower, self.upper))
    }

    fn find(&self, term: &str) -> Result<usize> {
        self.terms.iter().position(|(n, _)| n == term).ok_or_else(|| Error::Invalid {
            what: format!("term {term}"),
            reason: format!(
                "{} has no such term (it has: {})",
                self.name,
                self.terms.iter().map(|(n, _)| n.as_str()).collect::<Vec<_>>().join(", ")
            ),
        })
    }
}

/// One rule: the conjunction of its conditions implies each of its conclusions.
#[derive(Debug, Clone, PartialEq)]
struct Rule {
    /// (input, term, negated).
    conditions: Vec<(usize, usize, bool)>,
    /// (output, term).
    conclusions: Vec<(usize, usize)>,
}

/// A Mamdani rule base: inputs, outputs and rules; AND is the minimum, NOT is `1 − μ`, the
/// rules' implications are clipped (min) and aggregated by the maximum, and each output is the
/// centroid of its aggregated set sampled at `samples` points of its range.
#[derive(Debug, Clone)]
pub struct RuleBase {
    name: String,
    inputs: Vec<Variable>,
    outputs: Vec<Variable>,
    rules: Vec<Rule>,
    samples: usize,
    strength: Vec<f64>,
}

impl RuleBase {
    /// A rule base without rules, sampling each output at 201 points.
    ///
    /// # Errors
    /// [`Error::Invalid`] for no inputs or outputs, or two variables of the same name.
    pub fn new(name: &str, inputs: Vec<Variable>, outputs: Vec<Variable>) -> Result<Self> {
        if inputs.is_empty() || outputs.is_empty() {
            return Err(Error::Invalid {
                what: format!("rule base {name}"),
                reason: "needs at least one input and one output".into(),
            });
        }
        let mut names: Vec<&str> = inputs.iter().chain(&outputs).map(|v| v.name.as_str()).collect();
        names.sort_unstable();
        if let Some(w) = names.windows(2).find(|w| w[0] == w[1]) {
            return Err(Error::Invalid {
                what: format!("rule base {name}"),
                reason: format!("two variables are named {}", w[0]),
            });
        }
        Ok(RuleBase {
            name: name.into(),
            inputs,
            outputs,
            rules: Vec::new(),
            samples: 201,
            strength: Vec::new(),
        })
    }

    /// Adds a rule in the notes' form: `IF (A IS X) AND (B IS NOT Y) THEN (C IS Z) AND (D IS W)`
    /// (keywords in any case, parentheses optional, variable and term names as defined).
    ///
    /// # Errors
    /// [`Error::Invalid`] naming the rule and what is wrong: a missing `IF`/`THEN`, a clause
    /// that is not `VARIABLE IS TERM`, an unknown variable or term (listing the known ones), an
    /// output used as a condition or an input as a conclusion.
    pub fn rule(mut self, text: &str) -> Result<Self> {
        let bad = |reason: String| Error::Invalid {
            what: format!("rule {text:?} of {}", self.name),
            reason,
        };
        let spaced = text.replace(['(', ')'], " ");
        let words: Vec<&str> = spaced.split_whitespace().collect();
        let keyword = |w: &str, k: &str| w.eq_ignore_ascii_case(k);
        if words.first().is_none_or(|w| !keyword(w, "IF")) {
            return Err(bad("must start with IF".into()));
        }
        let Some(then) = words.iter().position(|w| keyword(w, "THEN")) else {
            return Err(bad("has no THEN".into()));
        };
        let clauses = |part: &[&str]| -> Result<Vec<(String, String, bool)>> {
            let mut out = Vec::new();
            for clause in part.split(|w| keyword(w, "AND")) {
                match clause {
                    [v, is, t] if keyword(is, "IS") => {
                        out.push((v.to_string(), t.to_string(), false))
                    }
                    [v, is, not, t] if keyword(is, "IS") && keyword(not, "NOT") => {
                        out.push((v.to_string(), t.to_string(), true))
                    }
                    _ => {
                        return Err(bad(format!(
                            "\"{}\" is not \"VARIABLE IS TERM\" (or \"VARIABLE IS NOT TERM\")",
                            clause.join(" ")
                        )));
                    }
                }
            }
            Ok(out)
        };
        let (conditions, conclusions) = (clauses(&words[1..then])?, clauses(&words[then + 1..])?);
        let lookup = |vars: &[Variable],
                      which: &str,
                      other: &[Variable],
                      v: &str,
                      t: &str|
         -> Result<(usize, usize)> {
            let Some(i) = vars.iter().position(|x| x.name == v) else {
                let reason = if other.iter().any(|x| x.name == v) {
                    format!("{v} is not an {which} of this rule base")
                } else {
                    format!(
                        "{v} is not a variable here (the {which}s are: {})",
                        vars.iter().map(|x| x.name.as_str()).collect::<Vec<_>>().join(", ")
                    )
                };
                return Err(bad(reason));
            };
            let k = vars[i].find(t).map_err(|e| bad(e.to_string()))?;
            Ok((i, k))
        };
        let mut rule = Rule { conditions: Vec::new(), conclusions: Vec::new() };
        for (v, t, negated) in conditions {
            let (i, k) = lookup(&self.inputs, "input", &self.outputs, &v, &t)?;
            rule.conditions.push((i, k, negated));
        }
        for (v, t, negated) in conclusions {
            if negated {
                return Err(bad(format!("a conclusion cannot be negated ({v} IS NOT {t})")));
            }
            let (i, k) = lookup(&self.outputs, "output", &self.inputs, &v, &t)?;
            rule.conclusions.push((i, k));
        }
        self.rules.push(rule);
        self.strength.push(0.0);
        Ok(self)
    }

    /// Sets the number of points (≥ 3) at which each output's aggregated set is sampled.
    ///
    /// # Errors
    /// [`Error::Invalid`] below 3.
    pub fn with_samples(mut self, samples: usize) -> Result<Self> {
        if samples < 3 {
            return Err(Error::Invalid {
                what: "samples".into(),
                reason: format!("needs at least 3, got {samples}"),
            });
        }
        self.samples = samples;
        Ok(self)
    }

    /// The inputs' names, in the order of [`evaluate`](Self::evaluate)'s `x`.
    pub fn input_names(&self) -> impl Iterator<Item = &str> {
        self.inputs.iter().map(|v| v.name.as_str())
    }

    /// The outputs' names, in the order of `y`.
    pub fn output_names(&self) -> impl Iterator<Item = &str> {
        self.outputs.iter().map(|v| v.name.as_str())
    }

    /// Infers the outputs `y` (len outputs) from the crisp inputs `x` (len inputs; clamped into
    /// their ranges). Returns the strength of the strongest rule: 0 when none fired, and then
    /// each output is its default.
    ///
    /// # Errors
    /// [`Error::Dimension`] for wrong lengths, [`Error::NotFinite`] naming a NaN or infinite
    /// input.
    pub fn evaluate(&mut self, x: &[f64], y: &mut [f64]) -> Result<f64> {
        if x.len() != self.inputs.len() {
            return Err(Error::Dimension {
                what: format!("inputs of {}", self.name),
                expected: self.inputs.len(),
                found: x.len(),
            });
        }
        if y.len() != self.outputs.len() {
            return Err(Error::Dimension {
                what: format!("outputs of {}", self.name),
                expected: self.outputs.len(),
                found: y.len(),
            });
        }
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(Error::NotFinite {
                what: format!("input {} of {}", self.inputs[i].name, self.name),
                value: x[i],
            });
        }
        let mut strongest = 0.0f64;
        for (rule, s) in self.rules.iter().zip(&mut self.strength) {
            *s = rule
                .conditions
                .iter()
                .map(|&(i, k, negated)| {
                    let mu = self.inputs[i].degree(k, x[i]);
                    if negated { 1.0 - mu } else { mu }
                })
                .fold(1.0, f64::min);
            strongest = strongest.max(*s);
        }
        for (o, (var, out)) in self.outputs.iter().zip(y.iter_mut()).enumerate() {
            let (mut num, mut den) = (0.0, 0.0);
            let n = self.samples;
            for p in 0..n {
                let v = var.lower + (var.upper - var.lower) * p as f64 / (n - 1) as f64;
                let mut mu = 0.0f64;
                for (rule, s) in self.rules.iter().zip(&self.strength) {
                    if *s == 0.0 {
                        continue;
                    }
                    for &(oi, k) in &rule.conclusions {
                        if oi == o {
                            mu = mu.max(s.min(var.terms[k].1.degree(v)));
                        }
                    }
                }
                num += mu * v;
                den += mu;
            }
            *out = if den > 0.0 { num / den } else { var.default };
        }
        Ok(strongest)
    }
}

/// The notes' coordination of two rule bases: `out = a · K + b · (1 − K)` per output, with the
/// context weight `K` clamped to [0, 1].
///
/// # Errors
/// [`Error::Dimension`] when the lengths differ, [`Error::NotFinite`] for a NaN weight.
pub fn blend(a: &[f64], b: &[f64], k: f64, out: &mut [f64]) -> Result<()> {
    if a.len() != b.len() || a.len() != out.len() {
        return Err(Error::Dimension {
            what: "blended outputs".into(),
            expected: a.len(),
            found: b.len().min(out.len()),
        });
    }
    if !k.is_finite() {
        return Err(Error::NotFinite { what: "context weight K".into(), value: k });
    }
    let k = k.clamp(0.0, 1.0);
    for ((o, x), y) in out.iter_mut().zip(a).zip(b) {
        *o = x * k + y * (1.0 - k);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn distance(name: &str) -> Variable {
        Variable::new(name, 0.0, 2.0)
            .unwrap()
            .term("NEAR", Membership::Trapezoid(0.0, 0.0, 0.3, 0.8))
            .unwrap()
            .term("FAR", Membership::Trapezoid(0.3, 0.8, 2.0, 2.0))
            .unwrap()
    }

    fn speed() -> Variable {
        Variable::new("Speed", 0.0, 1.0)
            .unwrap()
            .term("LOW", Membership::Triangle(0.0, 0.0, 0.5))
            .unwrap()
            .term("HIGH", Membership::Triangle(0.5, 1.0, 1.0))
            .unwrap()
    }

    #[test]
    fn memberships_have_their_corners() {
        let t = Membership::Triangle(0.0, 1.0, 3.0);
        let at = [-1.0, 0.0, 0.5, 1.0, 2.0, 3.0].map(|x| t.degree(x));
        for (d, want) in at.iter().zip([0.0, 0.0, 0.5, 1.0, 0.5, 0.0]) {
            assert!((d - want).abs() < 1e-15, "{at:?}");
        }
        let shoulder = Membership::Trapezoid(0.0, 0.0, 0.3, 0.8);
        let at = [0.0, 0.3, 0.55, 0.8].map(|x| shoulder.degree(x));
        for (d, want) in at.iter().zip([1.0, 1.0, 0.5, 0.0]) {
            assert!((d - want).abs() < 1e-15, "{at:?}");
        }
        let g = Membership::Gaussian { mean: 1.0, sigma: 0.5 };
        assert!((g.degree(1.5) - (-0.5f64).exp()).abs() < 1e-15);
    }

    #[test]
    fn a_rule_base_slows_down_near_an_obstacle() {
        let mut rb = RuleBase::new("speed", vec![distance("Front")], vec![speed()])
            .unwrap()
            .rule("IF (Front IS NEAR) THEN (Speed IS LOW)")
            .unwrap()
            .rule("if Front is not NEAR then Speed is HIGH")
            .unwrap();
        let mut y = [0.0];
        let s = rb.evaluate(&[0.1], &mut y).unwrap();
        // Only LOW fires, fully: the centroid of the triangle (0, 0, 0.5) is 1/6.
        assert_eq!(s, 1.0);
        assert!((y[0] - 1.0 / 6.0).abs() < 2e-3, "{}", y[0]);
        rb.evaluate(&[1.5], &mut y).unwrap();
        assert!((y[0] - 5.0 / 6.0).abs() < 2e-3, "{}", y[0]);
        // Monotone in between.
        let mut last = 0.0;
        for k in 0..=40 {
            rb.evaluate(&[k as f64 * 0.05], &mut y).unwrap();
            assert!(y[0] >= last - 1e-12, "not monotone at {}", k as f64 * 0.05);
            last = y[0];
        }
    }

    #[test]
    fn nothing_fires_gives_the_default() {
        let mut rb =
            RuleBase::new("x", vec![distance("Front")], vec![speed().with_default(0.0).unwrap()])
                .unwrap()
                .rule("IF Front IS NEAR THEN Speed IS LOW")
                .unwrap();
        let mut y = [1.0];
        assert_eq!(rb.evaluate(&[1.5], &mut y).unwrap(), 0.0);
        assert_eq!(y[0], 0.0);
    }

    #[test]
    fn the_notes_blend_is_linear_in_k() {
        let mut out = [0.0; 2];
        blend(&[1.0, -1.0], &[0.0, 1.0], 0.25, &mut out).unwrap();
        assert_eq!(out, [0.25, 0.5]);
        blend(&[1.0, -1.0], &[0.0, 1.0], 7.0, &mut out).unwrap();
        assert_eq!(out, [1.0, -1.0]);
        assert!(blend(&[1.0], &[0.0], f64::NAN, &mut out[..1]).is_err());
    }

    #[test]
    fn bad_rules_and_variables_are_named() {
        let rb = || RuleBase::new("lca", vec![distance("SL85")], vec![speed()]).unwrap();
        let e = rb().rule("(SL85 IS HIGH) THEN Speed IS LOW").unwrap_err().to_string();
        assert!(e.contains("must start with IF"), "{e}");
        let e = rb().rule("IF SL85 IS NEAR").unwrap_err().to_string();
        assert!(e.contains("no THEN"), "{e}");
        let e = rb().rule("IF SL85 IS HIGH THEN Speed IS LOW").unwrap_err().to_string();
        assert!(e.contains("HIGH") && e.contains("NEAR, FAR"), "{e}");
        let e = rb().rule("IF SR85 IS NEAR THEN Speed IS LOW").unwrap_err().to_string();
        assert!(e.contains("SR85") && e.contains("SL85"), "{e}");
        let e = rb().rule("IF Speed IS LOW THEN Speed IS LOW").unwrap_err().to_string();
        assert!(e.contains("not an input"), "{e}");
        let e = rb().rule("IF SL85 NEAR THEN Speed IS LOW").unwrap_err().to_string();
        assert!(e.contains("VARIABLE IS TERM"), "{e}");
        let e = rb().rule("IF SL85 IS NEAR THEN Speed IS NOT LOW").unwrap_err().to_string();
        assert!(e.contains("cannot be negated"), "{e}");
        assert!(Variable::new("a b", 0.0, 1.0).is_err());
        assert!(Variable::new("a", 1.0, 1.0).is_err());
        assert!(speed().term("LOW", Membership::Triangle(0.0, 0.1, 0.2)).is_err());
        assert!(speed().term("MID", Membership::Triangle(0.0, 0.3, 0.2)).is_err());
        assert!(RuleBase::new("twice", vec![speed()], vec![speed()]).is_err());
        let mut ok = rb().rule("IF SL85 IS NEAR THEN Speed IS LOW").unwrap();
        let e = ok.evaluate(&[f64::NAN], &mut [0.0]).unwrap_err().to_string();
        assert!(e.contains("SL85"), "{e}");
    }
}
