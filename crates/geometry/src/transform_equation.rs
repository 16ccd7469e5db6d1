//! The notes' product form of a transform equation, `Z·T6·E = B·G`: named factors, all but one
//! known, solved for the one unknown. (The same equations as a graph of frames, with loop
//! checks, are [`FrameGraph`](crate::FrameGraph).)

use std::collections::BTreeMap;

use crate::error::{Error, Result};
use crate::frame_graph::Residual;
use crate::pose::Pose;

/// The notes' product form of a transform equation, `A₁·A₂·…·Aₙ = B₁·…·Bₘ`, with named factors
/// (e.g. `Z·T6·E = B·G`), all but at most one of them known.
///
/// ```
/// use linkwork_geometry::{Pose, TransformEquation, rotation::rot_x};
/// # fn main() -> Result<(), linkwork_geometry::Error> {
/// let mut eq = TransformEquation::new(&["Z", "T6", "E"], &["B", "G"])?;
/// let (z, e) = (Pose::translation_xyz(0.0, 0.0, 0.5), Pose::translation_xyz(0.0, 0.0, 0.1));
/// let (b, g) = (Pose::translation_xyz(0.5, 0.1, 0.0), Pose::from_rotation(rot_x(3.14)));
/// eq.set("Z", z)?;
/// eq.set("E", e)?;
/// eq.set("B", b)?;
/// eq.set("G", g)?;
/// let (name, t6) = eq.solve()?;
/// assert_eq!(name, "T6");
/// assert!((z * t6 * e).distance(&(b * g)).0 < 1e-12);
/// # Ok(()) }
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct TransformEquation {
    lhs: Vec<String>,
    rhs: Vec<String>,
    known: BTreeMap<String, Pose>,
}

impl TransformEquation {
    /// An equation `lhs[0]·lhs[1]·… = rhs[0]·rhs[1]·…` of named factors.
    ///
    /// # Errors
    /// [`Error::InvalidEquation`] for an empty side, an empty name or a name used twice.
    pub fn new(lhs: &[&str], rhs: &[&str]) -> Result<Self> {
        if lhs.is_empty() || rhs.is_empty() {
            return Err(Error::InvalidEquation("each side needs at least one factor".into()));
        }
        let mut seen = std::collections::BTreeSet::new();
        for name in lhs.iter().chain(rhs) {
            if name.is_empty() {
                return Err(Error::InvalidEquation("a factor has an empty name".into()));
            }
            if !seen.insert(*name) {
                return Err(Error::InvalidEquation(format!("factor \"{name}\" appears twice")));
            }
        }
        Ok(TransformEquation {
            lhs: lhs.iter().map(|s| (*s).to_owned()).collect(),
            rhs: rhs.iter().map(|s| (*s).to_owned()).collect(),
            known: BTreeMap::new(),
        })
    }

    /// Gives the value of factor `name`.
    ///
    /// # Errors
    /// [`Error::InvalidEquation`] if the equation has no such factor.
    pub fn set(&mut self, name: &str, pose: Pose) -> Result<()> {
        if !self.lhs.iter().chain(&self.rhs).any(|n| n == name) {
            return Err(Error::InvalidEquation(format!("the equation has no factor \"{name}\"")));
        }
        self.known.insert(name.to_owned(), pose);
        Ok(())
    }

    fn product(&self, names: &[String]) -> Pose {
        names
            .iter()
            .fold(Pose::identity(), |acc, n| acc * self.known.get(n).copied().unwrap_or_default())
    }

    fn unknowns(&self) -> Vec<String> {
        self.lhs.iter().chain(&self.rhs).filter(|n| !self.known.contains_key(*n)).cloned().collect()
    }

    /// Solves for the one factor without a value: with `P·U·S` on its side and `Q` on the other,
    /// `U = P⁻¹·Q·S⁻¹` (e.g. `T6 = Z⁻¹·B·G·E⁻¹`, `B = Z·T6·E·G⁻¹`). Returns its name and value.
    ///
    /// # Errors
    /// [`Error::NoUnknown`] or [`Error::TooManyUnknowns`].
    pub fn solve(&self) -> Result<(String, Pose)> {
        let unknowns = self.unknowns();
        let name = match unknowns.as_slice() {
            [] => return Err(Error::NoUnknown),
            [one] => one.clone(),
            _ => return Err(Error::TooManyUnknowns { unknowns }),
        };
        let (side, other) =
            if self.lhs.contains(&name) { (&self.lhs, &self.rhs) } else { (&self.rhs, &self.lhs) };
        let k = side.iter().position(|n| *n == name).unwrap_or(0);
        let before = self.product(&side[..k]);
        let after = self.product(&side[k + 1..]);
        let value = before.inverse() * self.product(other) * after.inverse();
        Ok((name, value))
    }

    /// How far the two sides are apart when every factor is known: the distance between
    /// `lhs` and `rhs` products.
    ///
    /// # Errors
    /// [`Error::TooManyUnknowns`] if a factor has no value.
    pub fn residual(&self) -> Result<Residual> {
        let unknowns = self.unknowns();
        if !unknowns.is_empty() {
            return Err(Error::TooManyUnknowns { unknowns });
        }
        Ok(Residual::between(&self.product(&self.lhs), &self.product(&self.rhs)))
    }
}
