//! The controller manager: per tick `read → update → write` on one [`Hardware`], each
//! controller at an integer divisor of the base rate (the notes' PUMA: servo at 1143 Hz, the
//! trajectory level every 32nd tick, 35.7 Hz), on a deterministic clock (tick `k` is at time
//! `k·period`; no wall clock), with command interfaces claimed by one controller at a time, a
//! watchdog that holds the robot when a command goes stale, and overrun counting against the
//! caller's clock.

use crate::error::{Error, Result};
use crate::interface::{EFFORT, Handle, POSITION, VELOCITY};
use crate::system::{Hardware, System};

/// A controller: reads some state interfaces and writes the command interfaces it claims.
/// `update` runs every `divisor`-th tick and must not allocate.
pub trait Controller {
    /// Its name, for messages and claims.
    fn name(&self) -> &str;
    /// The command interfaces it claims (names), in the order of `update`'s `command`.
    fn command_interfaces(&self) -> Vec<String>;
    /// The state interfaces it reads (names), in the order of `update`'s `state`.
    fn state_interfaces(&self) -> Vec<String>;
    /// Activation, with the current values of its state interfaces (to hold where the robot
    /// is, to reset integrators).
    ///
    /// # Errors
    /// When it cannot start from this state.
    fn on_activate(&mut self, state: &[f64]) -> Result<()> {
        let _ = state;
        Ok(())
    }
    /// One update at time `t` (s) over `period` (s, its own: divisor × the base period):
    /// `state` holds its state interfaces, `command` receives its commands.
    ///
    /// # Errors
    /// A failure (a tolerance exceeded, a NaN); the manager stops the tick and reports it.
    fn update(&mut self, t: f64, period: f64, state: &[f64], command: &mut [f64]) -> Result<()>;
    /// Whether the last `update` produced fresh commands (default: always). A controller whose
    /// commands did not arrive (a stalled process, a lost link) says `false`, and the watchdog
    /// ages its commands as if it had not run.
    fn fresh(&self) -> bool {
        true
    }
}

/// The watchdog's hold: when an active controller's command is older than `stale_ticks`
/// base ticks, the manager commands the joint itself — a position interface the position
/// measured when the command went stale, a velocity interface 0, an effort interface the PD
/// `kp (q_hold − q) − kd q̇` (N·m/rad, N·m·s/rad) on the joint's position and velocity states.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Watchdog {
    /// Ticks a command may be old before it is stale.
    pub stale_ticks: u64,
    /// Stiffness of the effort hold.
    pub kp: f64,
    /// Damping of the effort hold.
    pub kd: f64,
}

/// What one [`ControllerManager::tick`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct TickReport {
    /// Controller updates run.
    pub updates: usize,
    /// Command interfaces the watchdog held this tick.
    pub held: usize,
}

/// One controller and its place in the manager.
struct Slot {
    controller: Box<dyn Controller>,
    divisor: u64,
    states: Vec<Handle>,
    commands: Vec<Handle>,
    state_buffer: Vec<f64>,
    command_buffer: Vec<f64>,
    active: bool,
}

/// Per claimed command interface: the last fresh tick and the watchdog's hold.
#[derive(Clone, Copy)]
struct Claim {
    controller: usize,
    fresh: u64,
    /// The joint's position and velocity state handles, if it has them.
    position: Option<Handle>,
    velocity: Option<Handle>,
    /// The position to hold, set when the command went stale.
    hold: Option<f64>,
}

/// Runs controllers on a [`Hardware`] at a fixed base rate.
pub struct ControllerManager<S: System> {
    hardware: Hardware<S>,
    period: f64,
    tick: u64,
    slots: Vec<Slot>,
    claims: Vec<Option<Claim>>,
    watchdog: Option<Watchdog>,
    overruns: u64,
}

/// The index of a controller in its manager.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ControllerId(pub usize);

impl<S: System> ControllerManager<S> {
    /// A manager of `hardware` ticking at `rate` (Hz).
    ///
    /// # Errors
    /// [`Error::Invalid`] for a rate that is not positive and finite.
    pub fn new(hardware: Hardware<S>, rate: f64) -> Result<Self> {
        if !(rate.is_finite() && rate > 0.0) {
            return Err(Error::Invalid {
                what: "rate".into(),
                reason: format!("must be positive and finite (Hz), got {rate}"),
            });
        }
        let claims = vec![None; hardware.commands().len()];
        Ok(ControllerManager {
            hardware,
            period: 1.0 / rate,
            tick: 0,
            slots: Vec::new(),
            claims,
            watchdog: None,
            overruns: 0,
        })
    }

    /// Holds the robot when a command is older than the watchdog's `stale_ticks`.
    ///
    /// # Errors
    /// [`Error::Invalid`] for zero ticks or negative or non-finite gains.
    pub fn with_watchdog(mut self, watchdog: Watchdog) -> Result<Self> {
        let gains_ok = [watchdog.kp, watchdog.kd].iter().all(|g| g.is_finite() && *g >= 0.0);
        if watchdog.stale_ticks == 0 || !gains_ok {
            return Err(Error::Invalid {
                what: "watchdog".into(),
                reason: format!(
                    "stale_ticks must be ≥ 1 and the gains ≥ 0 and finite, got {watchdog:?}"
                ),
            });
        }
        self.watchdog = Some(watchdog);
        Ok(self)
    }

    /// The hardware.
    pub fn hardware(&self) -> &Hardware<S> {
        &self.hardware
    }

    /// The hardware, writable (lifecycle transitions, the system's settings).
    pub fn hardware_mut(&mut self) -> &mut Hardware<S> {
        &mut self.hardware
    }

    /// The base period (s).
    pub fn period(&self) -> f64 {
        self.period
    }

    /// Ticks run so far; the next tick is at time `ticks() · period()`.
    pub fn ticks(&self) -> u64 {
        self.tick
    }

    /// Overruns counted by [`tick_at`](Self::tick_at).
    pub fn overruns(&self) -> u64 {
        self.overruns
    }

    /// Loads `controller`, updated every `divisor`-th tick, inactive; its interface names are
    /// resolved now.
    ///
    /// # Errors
    /// [`Error::Invalid`] for a zero divisor, [`Error::UnknownInterface`] naming an interface the
    /// hardware does not have.
    pub fn load(&mut self, controller: Box<dyn Controller>, divisor: u64) -> Result<ControllerId> {
        if divisor == 0 {
            return Err(Error::Invalid {
                what: format!("divisor of controller \"{}\"", controller.name()),
                reason: "must be at least 1 (every tick)".into(),
            });
        }
        let states = controller
            .state_interfaces()
            .iter()
            .map(|n| self.hardware.states().handle(n))
            .collect::<Result<Vec<_>>>()?;
        let commands = controller
            .command_interfaces()
            .iter()
            .map(|n| self.hardware.commands().handle(n))
            .collect::<Result<Vec<_>>>()?;
        let (ns, nc) = (states.len(), commands.len());
        self.slots.push(Slot {
            controller,
            divisor,
            states,
            commands,
            state_buffer: vec![0.0; ns],
            command_buffer: vec![0.0; nc],
            active: false,
        });
        Ok(ControllerId(self.slots.len() - 1))
    }

    /// Activates a loaded controller: claims its command interfaces, starts them on the
    /// hardware, and calls its `on_activate` with the current state (read now).
    ///
    /// # Errors
    /// [`Error::AlreadyClaimed`] naming the interface and its holder; the hardware's mode-switch
    /// errors; the controller's own.
    pub fn activate(&mut self, id: ControllerId) -> Result<()> {
        let slot = self.slot(id)?;
        if slot.active {
            return Ok(());
        }
        for h in &slot.commands {
            if let Some(c) = self.claims[h.0] {
                return Err(Error::AlreadyClaimed {
                    interface: self.hardware.commands().name(*h).to_owned(),
                    by: self.slots[c.controller].controller.name().to_owned(),
                });
            }
        }
        let names: Vec<String> =
            slot.commands.iter().map(|h| self.hardware.commands().name(*h).to_owned()).collect();
        let refs: Vec<&str> = names.iter().map(String::as_str).collect();
        self.hardware.switch_command_modes(&refs, &[])?;
        let t = self.tick as f64 * self.period;
        self.hardware.read(t, self.period)?;
        let slot = &mut self.slots[id.0];
        for (b, h) in slot.state_buffer.iter_mut().zip(&slot.states) {
            *b = self.hardware.states().get(*h);
        }
        if let Err(e) = slot.controller.on_activate(&slot.state_buffer) {
            self.hardware.switch_command_modes(&[], &refs)?;
            return Err(e);
        }
        slot.active = true;
        for (h, name) in slot.commands.iter().zip(&names) {
            let joint = name.split_once('/').map_or(name.as_str(), |(p, _)| p);
            let state = |q: &str| self.hardware.states().handle(&format!("{joint}/{q}")).ok();
            self.claims[h.0] = Some(Claim {
                controller: id.0,
                fresh: self.tick,
                position: state(POSITION),
                velocity: state(VELOCITY),
                hold: None,
            });
        }
        Ok(())
    }

    /// Deactivates a controller: releases its claims and stops its command interfaces.
    ///
    /// # Errors
    /// The hardware's mode-switch errors.
    pub fn deactivate(&mut self, id: ControllerId) -> Result<()> {
        let slot = self.slot(id)?;
        if !slot.active {
            return Ok(());
        }
        let names: Vec<String> =
            slot.commands.iter().map(|h| self.hardware.commands().name(*h).to_owned()).collect();
        let refs: Vec<&str> = names.iter().map(String::as_str).collect();
        self.hardware.switch_command_modes(&[], &refs)?;
        for h in &self.slots[id.0].commands {
            self.claims[h.0] = None;
        }
        self.slots[id.0].active = false;
        Ok(())
    }

    fn slot(&self, id: ControllerId) -> Result<&Slot> {
        self.slots.get(id.0).ok_or_else(|| Error::Invalid {
            what: "controller id".into(),
            reason: format!("{} is not loaded (the manager has {})", id.0, self.slots.len()),
        })
    }

    /// One tick at time `ticks() · period()`: read the hardware, update each active controller
    /// whose divisor divides the tick (with its own period), hold what the watchdog finds
    /// stale, write. Allocates nothing.
    ///
    /// # Errors
    /// The first failure of the hardware or of a controller, which ends the tick (the commands
    /// are not written).
    pub fn tick(&mut self) -> Result<TickReport> {
        let (k, period) = (self.tick, self.period);
        let t = k as f64 * period;
        self.hardware.read(t, period)?;
        let mut report = TickReport::default();
        for slot in self.slots.iter_mut().filter(|s| s.active && k % s.divisor == 0) {
            for (b, h) in slot.state_buffer.iter_mut().zip(&slot.states) {
                *b = self.hardware.states().get(*h);
            }
            slot.controller.update(
                t,
                period * slot.divisor as f64,
                &slot.state_buffer,
                &mut slot.command_buffer,
            )?;
            report.updates += 1;
            if !slot.controller.fresh() {
                continue;
            }
            let commands = self.hardware.commands_mut();
            for (h, c) in slot.commands.iter().zip(&slot.command_buffer) {
                commands.set(*h, *c);
            }
            for h in &slot.commands {
                if let Some(claim) = &mut self.claims[h.0] {
                    claim.fresh = k;
                    claim.hold = None;
                }
            }
        }
        if let Some(w) = self.watchdog {
            report.held = self.hold_stale(k, w);
        }
        self.hardware.write(t, period)?;
        self.tick += 1;
        Ok(report)
    }

    /// [`tick`](Self::tick), counting an overrun for every whole period the caller's clock
    /// `now` (s, on the manager's time axis) is behind the tick's scheduled time: a loop that
    /// cannot keep the rate shows it here.
    ///
    /// # Errors
    /// As [`tick`](Self::tick), and [`Error::NotFinite`] for a NaN `now`.
    pub fn tick_at(&mut self, now: f64) -> Result<TickReport> {
        if !now.is_finite() {
            return Err(Error::NotFinite { what: "now".into(), value: now });
        }
        let late = now - self.tick as f64 * self.period;
        if late >= self.period {
            self.overruns += (late / self.period).floor() as u64;
        }
        self.tick()
    }

    /// The watchdog's pass: commands whose controller has not refreshed them for more than
    /// `w.stale_ticks` ticks are replaced by the hold; returns how many.
    fn hold_stale(&mut self, k: u64, w: Watchdog) -> usize {
        let mut held = 0;
        for i in 0..self.claims.len() {
            let Some(claim) = &mut self.claims[i] else { continue };
            if k.saturating_sub(claim.fresh) <= w.stale_ticks {
                continue;
            }
            let states = self.hardware.states();
            let q = claim.position.map(|h| states.get(h));
            let qd = claim.velocity.map_or(0.0, |h| states.get(h));
            let hold = *claim.hold.get_or_insert(q.unwrap_or(0.0));
            let name = self.hardware.commands().names()[i].as_str();
            let quantity = name.split_once('/').map_or("", |(_, q)| q);
            let value = match quantity {
                POSITION => hold,
                EFFORT => w.kp * (hold - q.unwrap_or(hold)) - w.kd * qd,
                // Velocity and other commands: stop.
                _ => 0.0,
            };
            self.hardware.commands_mut().set(Handle(i), value);
            held += 1;
        }
        held
    }
}
