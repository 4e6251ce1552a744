//! Where the robot's time goes: the stages of its work, as spans of its own
//! clock (simulated time), so that a cycle's parts can be reported.

use serde::{Deserialize, Serialize};

/// A stage of the robot's work.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Phase {
    /// Measuring the command latency and calibrating the camera (once).
    Setup,
    /// To the parking pose (out of the camera's view).
    Park,
    /// Still out of the camera's view (parked, or ready where the arm
    /// starts), one image.
    Look,
    /// Over the ball and down to it, fingers opening.
    Reach,
    /// Fingers closing on the ball.
    Grasp,
    /// Up from the table with the ball.
    Lift,
    /// To the swing's start, still.
    WindUp,
    /// Accelerating to the release.
    Swing,
    /// Slowing down after the release, watching the flight.
    FollowThrough,
    /// Waiting: for the ball to settle and the ball boy, or a ball to be
    /// put back.
    Wait,
}

impl Phase {
    /// The phases of a pick-to-release cycle, in order.
    pub const CYCLE: [Phase; 7] = [
        Phase::Park,
        Phase::Look,
        Phase::Reach,
        Phase::Grasp,
        Phase::Lift,
        Phase::WindUp,
        Phase::Swing,
    ];
}

/// One stretch of one phase, from `start` to `end` (s, the robot's clock).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Span {
    pub phase: Phase,
    pub start: f64,
    pub end: f64,
}

/// The spans so far, and the one under way.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Timeline {
    spans: Vec<Span>,
    open: Option<(Phase, f64)>,
}

impl Timeline {
    /// Starts `phase` at time `t`, ending the one under way (entering the
    /// phase under way goes on with it).
    pub fn enter(&mut self, phase: Phase, t: f64) {
        if self.open.is_some_and(|(p, _)| p == phase) {
            return;
        }
        self.close(t);
        self.open = Some((phase, t));
    }

    /// Ends the phase under way at `t`.
    pub fn close(&mut self, t: f64) {
        if let Some((phase, start)) = self.open.take()
            && t > start
        {
            self.spans.push(Span { phase, start, end: t });
        }
    }

    pub fn spans(&self) -> &[Span] {
        &self.spans
    }
}

/// A cycle's seconds by phase, and in all.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Cycle {
    pub parts: std::collections::BTreeMap<Phase, f64>,
    pub total: f64,
}

impl Cycle {
    /// The spans' time within `[from, to)` by phase (a span cut at either end
    /// counts only its part inside).
    pub fn within(spans: &[Span], from: f64, to: f64) -> Cycle {
        let mut c = Cycle::default();
        for s in spans {
            let d = s.end.min(to) - s.start.max(from);
            if d > 0.0 {
                *c.parts.entry(s.phase).or_default() += d;
                c.total += d;
            }
        }
        c
    }

    /// Pick to release: the unbroken run of [`Phase::CYCLE`] spans that
    /// ends at `release` (in a game the arm parks while the ball boy
    /// works, so there the run starts at the look; where the first look
    /// came before the calibration, it starts at the reach).
    pub fn pick_to_release(spans: &[Span], release: f64) -> Option<Cycle> {
        let before: Vec<&Span> = spans.iter().filter(|s| s.start < release).collect();
        let run = before
            .iter()
            .rev()
            .take_while(|s| Phase::CYCLE.contains(&s.phase))
            .last()?;
        Some(Cycle::within(spans, run.start, release))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A timeline that entered each phase of `script` at its time and
    /// closed at `end`.
    fn played(script: &[(Phase, f64)], end: f64) -> Timeline {
        let mut t = Timeline::default();
        for &(phase, at) in script {
            t.enter(phase, at);
        }
        t.close(end);
        t
    }

    #[test]
    fn entering_the_phase_under_way_goes_on_with_it() {
        let t = played(
            &[(Phase::Reach, 0.0), (Phase::Reach, 0.4), (Phase::Grasp, 1.0)],
            1.5,
        );
        let spans: Vec<(Phase, f64, f64)> = t.spans().iter().map(|s| (s.phase, s.start, s.end)).collect();
        assert_eq!(spans, [(Phase::Reach, 0.0, 1.0), (Phase::Grasp, 1.0, 1.5)]);
    }

    #[test]
    fn spans_follow_the_phases_entered_and_totals_add_them_up() {
        // Entering Grasp at the instant Reach is entered leaves no empty span.
        let script = [
            (Phase::Look, 0.0),
            (Phase::Reach, 0.5),
            (Phase::Look, 1.5),
            (Phase::Reach, 1.7),
            (Phase::Grasp, 1.7),
        ];
        let mut t = played(&script, 2.0);
        let kinds: Vec<Phase> = t.spans().iter().map(|s| s.phase).collect();
        assert_eq!(kinds, [Phase::Look, Phase::Reach, Phase::Look, Phase::Grasp]);
        let all = Cycle::within(t.spans(), 0.0, 10.0);
        assert_eq!(all.parts.len(), 3);
        assert!(
            (all.parts[&Phase::Look] - 0.7).abs() < 1e-12 && (all.parts[&Phase::Reach] - 1.0).abs() < 1e-12
        );
        assert!((all.total - 2.0).abs() < 1e-12);
        // Cut at the ends.
        let late = Cycle::within(t.spans(), 1.6, 1.9);
        assert!(
            (late.parts[&Phase::Look] - 0.1).abs() < 1e-12 && (late.parts[&Phase::Grasp] - 0.2).abs() < 1e-12
        );
        // The unbroken run of cycle phases before the release.
        let c = Cycle::pick_to_release(t.spans(), 1.8).unwrap();
        assert!((c.total - 1.8).abs() < 1e-12, "{c:?}");
        assert!(Cycle::pick_to_release(t.spans(), 0.0).is_none());
        t.enter(Phase::Wait, 2.0);
        t.enter(Phase::Look, 3.0);
        t.enter(Phase::Swing, 3.5);
        t.close(4.0);
        let c = Cycle::pick_to_release(t.spans(), 3.9).unwrap();
        assert!(
            (c.total - 0.9).abs() < 1e-12,
            "from the look after the wait: {c:?}"
        );
    }
}
