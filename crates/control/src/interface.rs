//! Named state and command interfaces in flat buffers, as ros2_control's `StateInterface` and
//! `CommandInterface`: a name `prefix/quantity` (`joint1/position`, `joint1/effort`,
//! `ft_sensor/force.z`) and one `f64`. Names are looked up once, at set-up, into [`Handle`]s;
//! the loop reads and writes by handle into buffers allocated at construction.

use std::collections::HashMap;

use crate::error::{Error, Result};

/// Joint position (rad or m).
pub const POSITION: &str = "position";
/// Joint velocity (rad/s or m/s).
pub const VELOCITY: &str = "velocity";
/// Joint effort: torque (N·m) or force (N).
pub const EFFORT: &str = "effort";
/// Motor current (A).
pub const CURRENT: &str = "current";

/// `prefix/quantity`, e.g. `interface_name("joint1", POSITION)` = `joint1/position`.
pub fn interface_name(prefix: &str, quantity: &str) -> String {
    format!("{prefix}/{quantity}")
}

/// The index of one interface in its set's buffer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Handle(pub usize);

/// A set of named interfaces of one kind (state or command) and their values, in the order they
/// were added.
#[derive(Debug, Clone)]
pub struct InterfaceSet {
    owner: String,
    kind: &'static str,
    names: Vec<String>,
    index: HashMap<String, usize>,
    values: Vec<f64>,
}

impl InterfaceSet {
    /// The `kind` (`"state"` or `"command"`) interfaces of `owner`, named `names`, all zero.
    ///
    /// # Errors
    /// [`Error::DuplicateInterface`] for a repeated name, [`Error::Invalid`] for a name without
    /// the `prefix/quantity` form.
    pub fn new(owner: &str, kind: &'static str, names: Vec<String>) -> Result<Self> {
        let mut index = HashMap::with_capacity(names.len());
        for (i, name) in names.iter().enumerate() {
            let well_formed = name
                .split_once('/')
                .is_some_and(|(p, q)| !p.is_empty() && !q.is_empty() && !q.contains('/'));
            if !well_formed {
                return Err(Error::Invalid {
                    what: format!("{kind} interface name \"{name}\" of {owner}"),
                    reason: "must be prefix/quantity, e.g. joint1/position".into(),
                });
            }
            if index.insert(name.clone(), i).is_some() {
                return Err(Error::DuplicateInterface {
                    owner: owner.into(),
                    kind,
                    name: name.clone(),
                });
            }
        }
        let values = vec![0.0; names.len()];
        Ok(InterfaceSet { owner: owner.into(), kind, names, index, values })
    }

    /// The handle of `name`.
    ///
    /// # Errors
    /// [`Error::UnknownInterface`] naming it and listing what the set has.
    pub fn handle(&self, name: &str) -> Result<Handle> {
        self.index.get(name).map(|&i| Handle(i)).ok_or_else(|| {
            let mut known: Vec<&str> = self.names.iter().take(8).map(String::as_str).collect();
            if self.names.len() > 8 {
                known.push("…");
            }
            Error::UnknownInterface {
                owner: self.owner.clone(),
                kind: self.kind,
                name: name.into(),
                known: if known.is_empty() { "none".into() } else { known.join(", ") },
            }
        })
    }

    /// The names, in buffer order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The name of `h`.
    ///
    /// # Panics
    /// If `h` is not a handle of this set (a caller bug).
    pub fn name(&self, h: Handle) -> &str {
        &self.names[h.0]
    }

    /// The number of interfaces.
    pub fn len(&self) -> usize {
        self.names.len()
    }

    /// Whether the set is empty.
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    /// The value of `h`.
    ///
    /// # Panics
    /// If `h` is not a handle of this set.
    #[inline]
    pub fn get(&self, h: Handle) -> f64 {
        self.values[h.0]
    }

    /// Sets the value of `h`.
    ///
    /// # Panics
    /// If `h` is not a handle of this set.
    #[inline]
    pub fn set(&mut self, h: Handle, value: f64) {
        self.values[h.0] = value;
    }

    /// Every value, in buffer order.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// Every value, writable.
    pub fn values_mut(&mut self) -> &mut [f64] {
        &mut self.values
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_resolve_to_handles_and_bad_names_are_named() {
        let names = vec![interface_name("j1", POSITION), interface_name("j1", EFFORT)];
        let mut set = InterfaceSet::new("arm", "command", names).unwrap();
        let h = set.handle("j1/effort").unwrap();
        set.set(h, 2.5);
        assert_eq!(set.values(), &[0.0, 2.5]);
        assert_eq!(set.name(h), "j1/effort");
        let e = set.handle("j2/effort").unwrap_err().to_string();
        assert_eq!(
            e,
            "arm has no command interface \"j2/effort\" (it has: j1/position, j1/effort)"
        );
        let e = InterfaceSet::new("arm", "state", vec!["a/x".into(), "a/x".into()]).unwrap_err();
        assert!(matches!(e, Error::DuplicateInterface { ref name, .. } if name == "a/x"), "{e}");
        let e = InterfaceSet::new("arm", "state", vec!["position".into()]).unwrap_err();
        assert!(e.to_string().contains("must be prefix/quantity"), "{e}");
    }
}
