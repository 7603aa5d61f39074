//! Loss and regain of contact, recorded with time and tire, never silently ignored.

/// A change of contact state of one tire.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactEvent {
    /// Time (s).
    pub t: f64,
    /// Index of the tire in the model's tire list.
    pub tire: usize,
    /// `true`: contact lost (the force reached zero); `false`: regained.
    pub lost: bool,
}

/// Tracks which tires are in contact and records every change.
#[derive(Debug, Clone)]
pub struct ContactMonitor {
    in_contact: Vec<bool>,
    events: Vec<ContactEvent>,
}

impl ContactMonitor {
    /// `n_tires` tires, all in contact.
    pub fn new(n_tires: usize) -> Self {
        Self {
            in_contact: vec![true; n_tires],
            // Room for many events up front, so the hot loop rarely grows the vector.
            events: Vec::with_capacity(1024),
        }
    }

    /// Report the force of tire `tire` at time `t`; a change of state becomes an event.
    #[inline]
    pub fn observe(&mut self, t: f64, tire: usize, force: f64) {
        let touching = force > 0.0;
        if touching != self.in_contact[tire] {
            self.in_contact[tire] = touching;
            self.events.push(ContactEvent {
                t,
                tire,
                lost: !touching,
            });
        }
    }

    pub fn events(&self) -> &[ContactEvent] {
        &self.events
    }

    pub fn in_contact(&self, tire: usize) -> bool {
        self.in_contact[tire]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn loss_and_regain_are_recorded_once_each() {
        let mut m = ContactMonitor::new(3);
        for (t, f) in [(0.0, 10.0), (0.1, 0.0), (0.2, 0.0), (0.3, 5.0)] {
            m.observe(t, 1, f);
        }
        assert_eq!(
            m.events(),
            &[
                ContactEvent {
                    t: 0.1,
                    tire: 1,
                    lost: true
                },
                ContactEvent {
                    t: 0.3,
                    tire: 1,
                    lost: false
                }
            ]
        );
        assert!(m.in_contact(0) && m.in_contact(1));
    }
}
