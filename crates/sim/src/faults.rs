//! Fault injection: what goes wrong with real hardware, scheduled by control tick — a sensor
//! that drops out or sticks, a latency spike, a drive that saturates — around any
//! [`System`], and a controller whose commands stop arriving (which the controller manager's
//! watchdog must catch).

use linkwork_control::{Controller, EFFORT, Result as ControlResult, System, interface_name};

use crate::error::{Error, Result};

/// When a fault is active: from control tick `start` (the tick's `read` and `write`), for
/// `ticks` ticks (`u64::MAX`: for ever).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Window {
    /// First tick (0-based, counted in `write` calls).
    pub start: u64,
    /// Length in ticks.
    pub ticks: u64,
}

impl Window {
    /// Whether tick `k` is inside.
    pub fn contains(&self, k: u64) -> bool {
        k >= self.start && k - self.start < self.ticks
    }
}

/// A fault of the hardware.
#[derive(Debug, Clone, PartialEq)]
pub enum Fault {
    /// The state interface `state` stops updating: it reads its last value before the window
    /// (a bus that drops frames, a driver that repeats the last reading).
    Dropout {
        /// The state interface, e.g. `joint2/position`.
        state: String,
        /// When.
        window: Window,
    },
    /// The state interface `state` reads `value` (a stuck or broken encoder).
    Stuck {
        /// The state interface.
        state: String,
        /// What it reads.
        value: f64,
        /// When.
        window: Window,
    },
    /// Every state arrives `ticks` ticks late (the readings of `ticks` ticks ago).
    LatencySpike {
        /// The extra delay, ticks (1 … 1000).
        ticks: usize,
        /// When.
        window: Window,
    },
    /// The effort command of `joint` saturates at `limit` (N·m or N): a drive that overheats.
    Saturation {
        /// The joint.
        joint: String,
        /// The effort it can still deliver (≥ 0).
        limit: f64,
        /// When.
        window: Window,
    },
}

impl Fault {
    /// When the fault is active.
    pub fn window(&self) -> Window {
        match self {
            Fault::Dropout { window, .. }
            | Fault::Stuck { window, .. }
            | Fault::LatencySpike { window, .. }
            | Fault::Saturation { window, .. } => *window,
        }
    }

    /// A short name: `dropout`, `stuck`, `latency`, `saturation`.
    pub fn kind(&self) -> &'static str {
        match self {
            Fault::Dropout { .. } => "dropout",
            Fault::Stuck { .. } => "stuck",
            Fault::LatencySpike { .. } => "latency",
            Fault::Saturation { .. } => "saturation",
        }
    }
}

/// What a fault did: the ticks it was active and how many values it changed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct FaultEffect {
    /// Ticks during which it was active.
    pub active_ticks: u64,
    /// State values (dropout, stuck, latency) or commands (saturation) it changed.
    pub changed: u64,
}

/// A fault resolved against the system's interfaces.
enum Armed {
    State { index: usize, value: Option<f64> },
    Latency { ticks: usize },
    Saturation { command: usize, limit: f64 },
}

/// A [`System`] with scheduled [`Fault`]s. Its interfaces are the inner system's.
pub struct FaultInjector<S> {
    inner: S,
    faults: Vec<(Fault, Armed)>,
    effects: Vec<FaultEffect>,
    /// The last state read before each dropout window (per fault).
    held: Vec<f64>,
    /// Past states for latency spikes: a ring of `depth` rows.
    history: Vec<f64>,
    depth: usize,
    head: usize,
    filled: usize,
    tick: u64,
    width: usize,
    command: Vec<f64>,
    states: Vec<String>,
}

impl<S: System> FaultInjector<S> {
    /// `inner` with `faults`.
    ///
    /// # Errors
    /// [`Error::Unknown`] for a state interface or a joint's effort command the system lacks;
    /// [`Error::Invalid`] for a latency of 0 or above 1000 ticks, a negative or NaN saturation
    /// limit, an empty window.
    pub fn new(inner: S, faults: Vec<Fault>) -> Result<Self> {
        let states = inner.state_interface_names();
        let commands = inner.command_interface_names();
        let owner = inner.name().to_owned();
        let unknown = |kind: &'static str, name: &str, known: &[String]| Error::Unknown {
            kind,
            name: name.to_owned(),
            owner: owner.clone(),
            known: known.iter().take(8).cloned().collect::<Vec<_>>().join(", "),
        };
        let mut armed = Vec::new();
        let mut depth = 1;
        for (i, f) in faults.into_iter().enumerate() {
            let what = format!("fault {i} ({})", f.kind());
            if f.window().ticks == 0 {
                return Err(Error::Invalid { what, reason: "its window has 0 ticks".into() });
            }
            let a = match &f {
                Fault::Dropout { state, .. } | Fault::Stuck { state, .. } => {
                    let index = states
                        .iter()
                        .position(|n| n == state)
                        .ok_or_else(|| unknown("state interface", state, &states))?;
                    let value = match &f {
                        Fault::Stuck { value, .. } if !value.is_finite() => {
                            return Err(Error::NotFinite { what, value: *value });
                        }
                        Fault::Stuck { value, .. } => Some(*value),
                        _ => None,
                    };
                    Armed::State { index, value }
                }
                Fault::LatencySpike { ticks, .. } => {
                    if !(1..=1000).contains(ticks) {
                        return Err(Error::Invalid {
                            what,
                            reason: format!("the latency must be 1 … 1000 ticks, got {ticks}"),
                        });
                    }
                    depth = depth.max(ticks + 1);
                    Armed::Latency { ticks: *ticks }
                }
                Fault::Saturation { joint, limit, .. } => {
                    let name = interface_name(joint, EFFORT);
                    let command = commands
                        .iter()
                        .position(|n| *n == name)
                        .ok_or_else(|| unknown("effort command of joint", joint, &commands))?;
                    if limit.is_nan() || *limit < 0.0 {
                        return Err(Error::Invalid {
                            what,
                            reason: format!("the limit must be ≥ 0 (N·m or N), got {limit}"),
                        });
                    }
                    Armed::Saturation { command, limit: *limit }
                }
            };
            armed.push((f, a));
        }
        let width = states.len();
        Ok(FaultInjector {
            effects: vec![FaultEffect::default(); armed.len()],
            held: vec![f64::NAN; armed.len()],
            faults: armed,
            history: vec![0.0; depth * width],
            depth,
            head: 0,
            filled: 0,
            tick: 0,
            width,
            command: vec![0.0; commands.len()],
            states,
            inner,
        })
    }

    /// The inner system.
    pub fn inner(&self) -> &S {
        &self.inner
    }

    /// The inner system, mutably.
    pub fn inner_mut(&mut self) -> &mut S {
        &mut self.inner
    }

    /// The inner system's state at the last read, before the faults.
    pub fn true_state(&self) -> &[f64] {
        let newest = (self.head + self.depth - 1) % self.depth;
        &self.history[newest * self.width..(newest + 1) * self.width]
    }

    /// The faults and what each did so far.
    pub fn effects(&self) -> impl Iterator<Item = (&Fault, FaultEffect)> {
        self.faults.iter().map(|(f, _)| f).zip(self.effects.iter().copied())
    }

    /// Applies the state faults of tick `k` to `state` (the inner system's reading).
    fn corrupt(&mut self, state: &mut [f64]) {
        let k = self.tick;
        // Keep the true reading for latency spikes.
        let w = self.width;
        self.history[self.head * w..(self.head + 1) * w].copy_from_slice(state);
        let newest = self.head;
        self.head = (self.head + 1) % self.depth;
        self.filled = (self.filled + 1).min(self.depth);
        for (i, (fault, armed)) in self.faults.iter().enumerate() {
            let on = fault.window().contains(k);
            match armed {
                Armed::Latency { ticks } if on => {
                    let back = (*ticks).min(self.filled - 1);
                    let row = (newest + self.depth - back) % self.depth;
                    let old = &self.history[row * w..(row + 1) * w];
                    let changed = old.iter().zip(state.iter()).filter(|(a, b)| a != b).count();
                    state.copy_from_slice(old);
                    self.effects[i].changed += changed as u64;
                }
                Armed::State { index, value } => {
                    if !on {
                        self.held[i] = state[*index];
                        continue;
                    }
                    let reading = value.unwrap_or(self.held[i]);
                    if reading != state[*index] {
                        self.effects[i].changed += 1;
                    }
                    state[*index] = reading;
                }
                _ => {}
            }
        }
    }
}

impl<S: System> System for FaultInjector<S> {
    fn name(&self) -> &str {
        self.inner.name()
    }
    fn state_interface_names(&self) -> Vec<String> {
        self.states.clone()
    }
    fn command_interface_names(&self) -> Vec<String> {
        self.inner.command_interface_names()
    }
    fn on_configure(&mut self) -> ControlResult<()> {
        self.inner.on_configure()
    }
    fn on_cleanup(&mut self) -> ControlResult<()> {
        self.inner.on_cleanup()
    }
    fn on_activate(&mut self) -> ControlResult<()> {
        self.inner.on_activate()
    }
    fn on_deactivate(&mut self) -> ControlResult<()> {
        self.inner.on_deactivate()
    }
    fn on_shutdown(&mut self) -> ControlResult<()> {
        self.inner.on_shutdown()
    }
    fn on_error(&mut self) -> ControlResult<()> {
        self.inner.on_error()
    }
    fn command_modes_changed(&mut self, active: &[bool]) -> ControlResult<()> {
        self.inner.command_modes_changed(active)
    }

    fn attach_object(&mut self, object: &str, link: &str) -> ControlResult<bool> {
        self.inner.attach_object(object, link)
    }
    fn detach_object(&mut self, object: &str) -> ControlResult<bool> {
        self.inner.detach_object(object)
    }
    fn object_pose(&self, object: &str) -> Option<linkwork_geometry::Pose> {
        self.inner.object_pose(object)
    }

    fn read(&mut self, t: f64, period: f64, state: &mut [f64]) -> ControlResult<()> {
        self.inner.read(t, period, state)?;
        self.corrupt(state);
        Ok(())
    }

    fn write(
        &mut self,
        t: f64,
        period: f64,
        command: &[f64],
        active: &[bool],
    ) -> ControlResult<()> {
        let k = self.tick;
        self.command.copy_from_slice(command);
        for (i, (fault, armed)) in self.faults.iter().enumerate() {
            let on = fault.window().contains(k);
            if on {
                self.effects[i].active_ticks += 1;
            }
            if let (true, Armed::Saturation { command, limit }) = (on, armed) {
                let c = self.command[*command];
                let clamped = c.clamp(-limit, *limit);
                if clamped != c {
                    self.effects[i].changed += 1;
                }
                self.command[*command] = clamped;
            }
        }
        self.tick += 1;
        self.inner.write(t, period, &self.command, active)
    }
}

/// A controller whose commands stop arriving from tick `start` on (a crashed process, a
/// broken link): from then its `update` neither runs nor refreshes its commands, so the
/// controller manager's watchdog finds them stale.
pub struct Stalled<C> {
    inner: C,
    start: u64,
    updates: u64,
}

impl<C: Controller> Stalled<C> {
    /// `inner`, stalling at its `start`-th update.
    pub fn new(inner: C, start: u64) -> Self {
        Stalled { inner, start, updates: 0 }
    }
}

impl<C: Controller> Controller for Stalled<C> {
    fn name(&self) -> &str {
        self.inner.name()
    }
    fn command_interfaces(&self) -> Vec<String> {
        self.inner.command_interfaces()
    }
    fn state_interfaces(&self) -> Vec<String> {
        self.inner.state_interfaces()
    }
    fn on_activate(&mut self, state: &[f64]) -> ControlResult<()> {
        self.inner.on_activate(state)
    }
    fn update(
        &mut self,
        t: f64,
        period: f64,
        state: &[f64],
        command: &mut [f64],
    ) -> ControlResult<()> {
        self.updates += 1;
        if self.updates > self.start {
            return Ok(());
        }
        self.inner.update(t, period, state, command)
    }
    fn fresh(&self) -> bool {
        self.updates <= self.start
    }
}
