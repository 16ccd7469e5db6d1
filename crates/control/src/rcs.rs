//! An RCS-style hierarchy (Albus' Real-time Control System reference model, the notes' last
//! part): levels of behaviour generation (BG) that form a command chain, each running at its
//! own period — the higher, the slower — and sharing a world model (WM) that sensory
//! processing (SP) keeps up to date.
//!
//! Each tick of the base period, the levels that are due first *sense* bottom-up (each folds
//! what it needs into the world model), then *plan* top-down: a level turns the command of the
//! level above (its goal) into a command for the level below (its subgoal). A level that is
//! not due holds its last subgoal, so the lower, faster levels keep working towards it — the
//! servo and trajectory levels of the PUMA (1143 Hz and 35.7 Hz) are the two lowest levels of
//! such a tree. Deterministic (the clock is the tick count) and allocation-free per tick.

use crate::error::{Error, Result};

/// One level of the hierarchy.
pub trait Level<W> {
    /// Its name, for errors and reports.
    fn name(&self) -> &str;
    /// Sensory processing at time `t` (s): update the shared world model. Runs bottom-up,
    /// before any planning of the tick. By default nothing.
    fn sense(&mut self, t: f64, world: &mut W) {
        let _ = (t, world);
    }
    /// Behaviour generation at time `t` over `period` (s, this level's own): from `goal` (the
    /// command of the level above, or the hierarchy's goal at the top) and the world model,
    /// write the command for the level below into `subgoal` (or the hierarchy's output at the
    /// bottom).
    ///
    /// # Errors
    /// A failure, which stops the tick and names the level.
    fn plan(
        &mut self,
        t: f64,
        period: f64,
        goal: &[f64],
        world: &W,
        subgoal: &mut [f64],
    ) -> Result<()>;
}

struct Slot<W> {
    level: Box<dyn Level<W>>,
    divisor: u64,
    /// The command it sends down (len: its output width).
    output: Vec<f64>,
    runs: u64,
}

/// Levels from the top (slowest) down, a world model `W`, and the base period.
pub struct Hierarchy<W> {
    slots: Vec<Slot<W>>,
    world: W,
    period: f64,
    goal_len: usize,
    tick: u64,
}

impl<W> Hierarchy<W> {
    /// A hierarchy with the world model `world` ticking every `period` seconds, whose top level
    /// takes goals of `goal_len` values.
    ///
    /// # Errors
    /// [`Error::Invalid`] for a period that is not positive and finite.
    pub fn new(world: W, period: f64, goal_len: usize) -> Result<Self> {
        if !(period.is_finite() && period > 0.0) {
            return Err(Error::Invalid {
                what: "base period".into(),
                reason: format!("must be positive and finite (s), got {period}"),
            });
        }
        Ok(Hierarchy { slots: Vec::new(), world, period, goal_len, tick: 0 })
    }

    /// Adds `level` below the levels added so far, running every `divisor`-th tick and sending
    /// `output_len` values down (the last level's are the hierarchy's output).
    ///
    /// # Errors
    /// [`Error::Invalid`] for a divisor of 0, or one that the level above's divisor is not a
    /// multiple of (a higher level must run at a whole fraction of the rate of the one below,
    /// so that its new subgoal arrives on a tick where the lower level runs).
    pub fn level(
        mut self,
        level: Box<dyn Level<W>>,
        divisor: u64,
        output_len: usize,
    ) -> Result<Self> {
        if divisor == 0 {
            return Err(Error::Invalid {
                what: format!("divisor of level \"{}\"", level.name()),
                reason: "must be at least 1 (every tick)".into(),
            });
        }
        if let Some(above) = self.slots.last()
            && !above.divisor.is_multiple_of(divisor)
        {
            return Err(Error::Invalid {
                what: format!("divisor of level \"{}\"", level.name()),
                reason: format!(
                    "{divisor} does not divide the divisor {} of the level above (\"{}\"): a \
                     level runs at a whole multiple of the rate of the level above it",
                    above.divisor,
                    above.level.name()
                ),
            });
        }
        self.slots.push(Slot { level, divisor, output: vec![0.0; output_len], runs: 0 });
        Ok(self)
    }

    /// The world model.
    pub fn world(&self) -> &W {
        &self.world
    }

    /// The world model, to write measurements into before a tick.
    pub fn world_mut(&mut self) -> &mut W {
        &mut self.world
    }

    /// How often level `k` (0 is the top) has planned.
    pub fn runs(&self, k: usize) -> Option<u64> {
        self.slots.get(k).map(|s| s.runs)
    }

    /// Ticks run.
    pub fn ticks(&self) -> u64 {
        self.tick
    }

    /// One base tick towards `goal`: the due levels sense bottom-up, then plan top-down.
    /// Returns the bottom level's command (held from its last run).
    ///
    /// # Errors
    /// [`Error::Dimension`] for a goal of the wrong length, [`Error::Invalid`] for a hierarchy
    /// without levels, and a level's failure as [`Error::Hardware`] naming it.
    pub fn step(&mut self, goal: &[f64]) -> Result<&[f64]> {
        if goal.len() != self.goal_len {
            return Err(Error::Dimension {
                what: "goal".into(),
                expected: self.goal_len,
                found: goal.len(),
            });
        }
        if self.slots.is_empty() {
            return Err(Error::Invalid {
                what: "hierarchy".into(),
                reason: "has no levels".into(),
            });
        }
        let t = self.tick as f64 * self.period;
        for slot in self.slots.iter_mut().rev() {
            if self.tick.is_multiple_of(slot.divisor) {
                slot.level.sense(t, &mut self.world);
            }
        }
        for k in 0..self.slots.len() {
            let (above, rest) = self.slots.split_at_mut(k);
            let slot = &mut rest[0];
            if !self.tick.is_multiple_of(slot.divisor) {
                continue;
            }
            let input = above.last().map_or(goal, |a| a.output.as_slice());
            let period = slot.divisor as f64 * self.period;
            slot.level.plan(t, period, input, &self.world, &mut slot.output).map_err(|e| {
                Error::Hardware {
                    owner: format!("level \"{}\"", slot.level.name()),
                    during: "plan",
                    reason: e.to_string(),
                }
            })?;
            slot.runs += 1;
        }
        self.tick += 1;
        Ok(&self.slots[self.slots.len() - 1].output)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Records the order of its calls into the world model.
    struct Probe(&'static str);

    impl Level<Vec<String>> for Probe {
        fn name(&self) -> &str {
            self.0
        }
        fn sense(&mut self, t: f64, world: &mut Vec<String>) {
            world.push(format!("{} senses at {t}", self.0));
        }
        fn plan(
            &mut self,
            _: f64,
            period: f64,
            goal: &[f64],
            _: &Vec<String>,
            subgoal: &mut [f64],
        ) -> Result<()> {
            // Each level adds its period to the goal it got.
            subgoal[0] = goal[0] + period;
            Ok(())
        }
    }

    #[test]
    fn levels_run_at_their_periods_sense_bottom_up_and_plan_top_down() {
        let mut h = Hierarchy::new(Vec::new(), 0.001, 1)
            .unwrap()
            .level(Box::new(Probe("mission")), 100, 1)
            .unwrap()
            .level(Box::new(Probe("path")), 10, 1)
            .unwrap()
            .level(Box::new(Probe("servo")), 1, 1)
            .unwrap();
        let out = h.step(&[0.0]).unwrap()[0];
        // 0 + 0.1 + 0.01 + 0.001.
        assert!((out - 0.111).abs() < 1e-15, "{out}");
        assert_eq!(
            h.world()[..3],
            ["servo senses at 0", "path senses at 0", "mission senses at 0"]
        );
        h.world_mut().clear();
        for _ in 1..1000 {
            h.step(&[0.0]).unwrap();
        }
        assert_eq!([h.runs(0), h.runs(1), h.runs(2)], [Some(10), Some(100), Some(1000)]);
        assert_eq!(h.ticks(), 1000);
        assert_eq!(h.world().iter().filter(|s| s.starts_with("mission")).count(), 9);
        assert!(h.runs(3).is_none());
    }

    #[test]
    fn divisors_must_nest_and_goals_fit() {
        let e = Hierarchy::new(Vec::new(), 0.001, 1)
            .unwrap()
            .level(Box::new(Probe("a")), 10, 1)
            .unwrap()
            .level(Box::new(Probe("b")), 3, 1)
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains("\"b\"") && e.contains("3 does not divide the divisor 10"), "{e}");
        let mut h = Hierarchy::<Vec<String>>::new(Vec::new(), 0.001, 2).unwrap();
        assert!(h.step(&[0.0, 0.0]).unwrap_err().to_string().contains("no levels"));
        let mut h = h.level(Box::new(Probe("a")), 1, 1).unwrap();
        assert!(h.step(&[0.0]).is_err());
        assert!(Hierarchy::new((), 0.0, 1).is_err());
    }
}
