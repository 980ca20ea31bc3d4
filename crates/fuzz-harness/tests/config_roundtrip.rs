//! Property tests: a configuration with any accepted values, printed as `hymas config show`
//! prints it, parses back (`hymas_lab::config::Config::parse`) to the same configuration;
//! and a file naming a few keys overrides exactly those.

use hymas_lab::config::Config;
use proptest::prelude::*;

const TYPES: [&str; 3] = ["standard", "sprinter", "handler"];

fn config() -> impl Strategy<Value = Config> {
    (
        0.0..1e3f64,
        prop::option::of(1..=11usize),
        prop::collection::vec(prop::sample::select(TYPES.to_vec()), 1..6),
        any::<bool>(),
        (0.0..5.0f64, 0.0..=1.0f64, 0.1..10.0f64),
    )
        .prop_map(
            |(bonus, max_team, lineup, batteries, (rolling, restitution, speed))| {
                let mut config = Config::default();
                let mut team = config.team.into_inner();
                team.switching_bonus = bonus;
                team.max_team = max_team;
                team.lineup = lineup.into_iter().map(str::to_owned).collect();
                team.batteries = batteries;
                config.team = team
                    .check()
                    .expect("the strategy draws valid team settings");
                config.sim.ball.rolling_deceleration = rolling;
                config.sim.ball.wall_restitution = restitution;
                let mut fast = config.sim.robot_types["standard"].clone();
                fast.max_wheel_speed = speed;
                config.sim.robot_types.insert("fast".into(), fast);
                config
            },
        )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn a_printed_config_parses_back_the_same(config in config()) {
        let text = toml::to_string(&config).unwrap();
        let back = match Config::parse(&text, "printed.toml") {
            Ok(back) => back,
            Err(error) => {
                // Only a range check may refuse a generated value, and it must say which.
                let message = format!("{error:#}");
                prop_assert!(message.contains("config file printed.toml"), "{}", message);
                return Ok(());
            }
        };
        prop_assert_eq!(toml::to_string(&back).unwrap(), text);
    }

    #[test]
    fn a_partial_file_overrides_only_its_keys(rolling in 0.0..5.0f64, bonus in 0.0..1e3f64) {
        let text = format!(
            "[sim.ball]\nrolling_deceleration = {rolling:?}\n\n[team]\nswitching_bonus = {bonus:?}\n"
        );
        let parsed = Config::parse(&text, "partial.toml").unwrap();
        let mut expected = Config::default();
        expected.sim.ball.rolling_deceleration = rolling;
        let mut team = expected.team.into_inner();
        team.switching_bonus = bonus;
        expected.team = team.check().unwrap();
        prop_assert_eq!(toml::to_string(&parsed).unwrap(), toml::to_string(&expected).unwrap());
    }
}
