//! The skills of each role on a differential-drive robot, one file per kind of play:
//! where roles stand, the keeper, blocking, and the attack (the push every role uses).
//! They turn the shared game view into a [`SkillTarget`](crate::decision::SkillTarget).

mod attack;
mod blocking;
mod keeper;
mod positions;
#[cfg(test)]
mod tests;

pub use attack::{SHOOTING_RANGE, attack, attack_within, shoot_through, shot_direction};
pub use blocking::block;
pub use keeper::keep_goal;
pub use positions::{go_to_pose, role_point};

pub(crate) use positions::{in_keeper_room, out_of_keeper_room};
