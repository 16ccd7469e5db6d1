//! Brooks' subsumption architecture (the notes' last part): layers of competence, each a
//! [`Behaviour`] that runs on every tick, where a higher layer that wants to act *suppresses*
//! the layers below it (its command replaces theirs) or *inhibits* them (their command is
//! blocked and the default command goes out).
//!
//! As in Brooks' suppressor and inhibitor nodes, a link has a time constant: once a higher
//! layer has asserted itself it keeps the lower layers off for `hold` seconds after its last
//! command (a suppressing layer repeats its last command meanwhile), so that a behaviour that
//! flickers on and off does not hand control back and forth on every tick.

use crate::error::{Error, Result};

/// A competence: given what is sensed, it may want to command.
pub trait Behaviour<S, C> {
    /// Its name, for reports.
    fn name(&self) -> &str;
    /// Its command at time `t` (s), or `None` when it does not want to act. Called on every
    /// tick whether or not a higher layer subsumes it (behaviours run concurrently and keep
    /// their own state).
    fn act(&mut self, t: f64, sensed: &S) -> Option<C>;
}

/// How a layer subsumes the layers below it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Link {
    /// Its command replaces theirs.
    Suppress,
    /// Their commands are blocked: the default command goes out.
    Inhibit,
}

/// Counts per layer since the architecture was built.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct LayerStats {
    /// Ticks on which the behaviour wanted to act.
    pub active: u64,
    /// Ticks on which this layer decided the output (by its command, its hold, or an
    /// inhibition).
    pub decided: u64,
    /// Ticks on which it wanted to act but a higher layer decided.
    pub subsumed: u64,
}

/// What one [`Subsumption::step`] sent out.
#[derive(Debug, Clone, PartialEq)]
pub struct Decision<C> {
    /// The command.
    pub command: C,
    /// The layer that decided (0 is the lowest), or `None` when no layer wanted to act and the
    /// default went out.
    pub layer: Option<usize>,
}

struct Layer<S, C> {
    behaviour: Box<dyn Behaviour<S, C>>,
    link: Link,
    hold: f64,
    last_active: Option<f64>,
    last: Option<C>,
    /// It acted on the current tick.
    now: bool,
    stats: LayerStats,
}

/// Layers of behaviours, the first added the lowest (see the [module docs](self)).
pub struct Subsumption<S, C> {
    layers: Vec<Layer<S, C>>,
    default: C,
}

impl<S, C: Clone> Subsumption<S, C> {
    /// An architecture without layers that sends `default` (e.g. "stop").
    pub fn new(default: C) -> Self {
        Subsumption { layers: Vec::new(), default }
    }

    /// Adds `behaviour` as the new highest layer, subsuming those below by `link` and holding
    /// them off `hold` seconds (≥ 0) after its last command.
    ///
    /// # Errors
    /// [`Error::Invalid`] for a negative or non-finite hold.
    pub fn layer(
        mut self,
        behaviour: Box<dyn Behaviour<S, C>>,
        link: Link,
        hold: f64,
    ) -> Result<Self> {
        if !(hold.is_finite() && hold >= 0.0) {
            return Err(Error::Invalid {
                what: format!("hold of layer \"{}\"", behaviour.name()),
                reason: format!("must be ≥ 0 and finite (s), got {hold}"),
            });
        }
        self.layers.push(Layer {
            behaviour,
            link,
            hold,
            last_active: None,
            last: None,
            now: false,
            stats: LayerStats::default(),
        });
        Ok(self)
    }

    /// The layers' names, lowest first.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.layers.iter().map(|l| l.behaviour.name())
    }

    /// Layer `k`'s counts.
    ///
    /// # Errors
    /// [`Error::Invalid`] for a layer index out of range.
    pub fn stats(&self, k: usize) -> Result<LayerStats> {
        self.layers.get(k).map(|l| l.stats).ok_or_else(|| Error::Invalid {
            what: "layer".into(),
            reason: format!("index {k} out of range (there are {} layers)", self.layers.len()),
        })
    }

    /// Runs every behaviour at time `t` (s; non-decreasing from call to call) and returns what
    /// goes out: the command of the highest layer that acts or still holds (the default when
    /// that layer inhibits), or the default when none does. The lowest layer always sends its
    /// own command: there is nothing below it to inhibit.
    pub fn step(&mut self, t: f64, sensed: &S) -> Decision<C> {
        for layer in &mut self.layers {
            layer.now = match layer.behaviour.act(t, sensed) {
                Some(c) => {
                    layer.last = Some(c);
                    layer.last_active = Some(t);
                    layer.stats.active += 1;
                    true
                }
                None => false,
            };
        }
        let decider = self
            .layers
            .iter()
            .rposition(|l| l.now || l.last_active.is_some_and(|t0| t - t0 < l.hold));
        for (k, l) in self.layers.iter_mut().enumerate() {
            match decider {
                Some(d) if d == k => l.stats.decided += 1,
                Some(d) if d > k && l.now => l.stats.subsumed += 1,
                _ => {}
            }
        }
        let command = match decider {
            Some(k) if k == 0 || self.layers[k].link == Link::Suppress => {
                self.layers[k].last.clone().unwrap_or_else(|| self.default.clone())
            }
            _ => self.default.clone(),
        };
        Decision { command, layer: decider }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Acts with `command` on the ticks where `when(t)` holds.
    struct Pulse {
        name: &'static str,
        command: i32,
        when: fn(f64) -> bool,
    }

    impl Behaviour<(), i32> for Pulse {
        fn name(&self) -> &str {
            self.name
        }
        fn act(&mut self, t: f64, _: &()) -> Option<i32> {
            (self.when)(t).then_some(self.command)
        }
    }

    fn pulse(name: &'static str, command: i32, when: fn(f64) -> bool) -> Box<Pulse> {
        Box::new(Pulse { name, command, when })
    }

    #[test]
    fn a_higher_layer_suppresses_on_every_tick_it_is_active() {
        // wander always, avoid in bursts, halt rarely (inhibiting: the default 0 goes out).
        let mut s = Subsumption::new(0)
            .layer(pulse("wander", 1, |_| true), Link::Suppress, 0.0)
            .unwrap()
            .layer(pulse("avoid", 2, |t| (t * 10.0) as i64 % 7 < 2), Link::Suppress, 0.0)
            .unwrap()
            .layer(pulse("halt", 3, |t| (5.0..5.5).contains(&t)), Link::Inhibit, 0.0)
            .unwrap();
        let (mut avoid_ticks, mut avoid_won) = (0, 0);
        for k in 0..10_000 {
            let t = k as f64 * 1e-3;
            let d = s.step(t, &());
            let halt = (5.0..5.5).contains(&t);
            let avoid = (t * 10.0) as i64 % 7 < 2;
            if halt {
                assert_eq!((d.command, d.layer), (0, Some(2)), "t = {t}");
            } else if avoid {
                avoid_ticks += 1;
                avoid_won += usize::from(d.command == 2 && d.layer == Some(1));
            } else {
                assert_eq!((d.command, d.layer), (1, Some(0)), "t = {t}");
            }
        }
        assert!(avoid_ticks > 2000, "{avoid_ticks}");
        assert_eq!(
            avoid_won, avoid_ticks,
            "avoid suppressed wander on {avoid_won} of {avoid_ticks} ticks"
        );
        let (wander, avoid, halt) = (s.stats(0).unwrap(), s.stats(1).unwrap(), s.stats(2).unwrap());
        assert_eq!(wander.active, 10_000);
        assert_eq!(wander.decided + wander.subsumed, 10_000);
        assert_eq!(halt.decided, 500);
        assert_eq!(avoid.decided as usize, avoid_ticks);
        assert_eq!(s.names().collect::<Vec<_>>(), ["wander", "avoid", "halt"]);
        assert!(s.stats(3).is_err());
    }

    #[test]
    fn a_suppression_holds_for_its_time_constant_then_times_out() {
        // avoid acts only at t < 0.1 s; with a 0.0505 s hold it keeps control until 0.15 s.
        let mut s = Subsumption::new(0)
            .layer(pulse("wander", 1, |_| true), Link::Suppress, 0.0)
            .unwrap()
            .layer(pulse("avoid", 2, |t| t < 0.1), Link::Suppress, 0.0505)
            .unwrap();
        let mut handed_back = None;
        for k in 0..300 {
            let t = k as f64 * 1e-3;
            let d = s.step(t, &());
            if d.command == 1 && handed_back.is_none() {
                handed_back = Some(k);
            }
            if handed_back.is_some() {
                assert_eq!(d.command, 1, "control came back to avoid at t = {t}");
            }
        }
        // Last active at tick 99 (t = 0.099 s); held while t − 0.099 < 0.0505, so tick 150 is
        // the first where wander is back.
        assert_eq!(handed_back, Some(150));
        assert!(
            Subsumption::<(), i32>::new(0)
                .layer(pulse("x", 1, |_| true), Link::Inhibit, -1.0)
                .is_err()
        );
    }

    #[test]
    fn with_no_layer_acting_the_default_goes_out() {
        let mut s = Subsumption::new(-1)
            .layer(pulse("sometimes", 5, |t| t > 1.0), Link::Suppress, 0.0)
            .unwrap();
        assert_eq!(s.step(0.5, &()), Decision { command: -1, layer: None });
        assert_eq!(s.step(1.5, &()), Decision { command: 5, layer: Some(0) });
    }
}
