//! Circuit breaker: after `k` consecutive failed queries stop calling the server for a
//! cool-down, then let one trial query through (half-open); its outcome closes or re-opens it.
//! Time is passed in so it can be tested without sleeping.

use std::time::{Duration, Instant};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BreakerState {
    Closed { failures: u32 },
    Open { until: Instant },
    HalfOpen,
}

#[derive(Debug, Clone)]
pub struct Breaker {
    k: u32,
    cooldown: Duration,
    state: BreakerState,
}

impl Breaker {
    pub fn new(k: u32, cooldown: Duration) -> Self {
        Self {
            k: k.max(1),
            cooldown,
            state: BreakerState::Closed { failures: 0 },
        }
    }

    pub fn state(&self) -> BreakerState {
        self.state
    }

    /// May a query be sent now? Moves Open -> HalfOpen once the cool-down is over.
    pub fn allow(&mut self, now: Instant) -> bool {
        match self.state {
            BreakerState::Closed { .. } | BreakerState::HalfOpen => true,
            BreakerState::Open { until } if now >= until => {
                self.state = BreakerState::HalfOpen;
                true
            }
            BreakerState::Open { .. } => false,
        }
    }

    pub fn on_success(&mut self) {
        self.state = BreakerState::Closed { failures: 0 };
    }

    /// Returns true if this failure opened the breaker.
    pub fn on_failure(&mut self, now: Instant) -> bool {
        let failures = match self.state {
            BreakerState::Closed { failures } => failures + 1,
            BreakerState::HalfOpen => self.k,
            BreakerState::Open { .. } => return false,
        };
        if failures >= self.k {
            self.state = BreakerState::Open {
                until: now + self.cooldown,
            };
            true
        } else {
            self.state = BreakerState::Closed { failures };
            false
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn opens_and_recovers() {
        let t0 = Instant::now();
        let mut b = Breaker::new(2, Duration::from_secs(10));
        assert!(!b.on_failure(t0));
        assert!(b.on_failure(t0));
        assert!(!b.allow(t0 + Duration::from_secs(5)));
        assert!(b.allow(t0 + Duration::from_secs(10)));
        assert_eq!(b.state(), BreakerState::HalfOpen);
        assert!(
            b.on_failure(t0 + Duration::from_secs(10)),
            "half-open trial failed"
        );
        assert!(b.allow(t0 + Duration::from_secs(20)));
        b.on_success();
        assert_eq!(b.state(), BreakerState::Closed { failures: 0 });
    }
}
