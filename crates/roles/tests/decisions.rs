//! Whole decisions through `Problem`, `RoleAssigner` and `Report`: hysteresis, both
//! qualification readings, both conditions of eq. (5), abilities changing at run time.

use hymas_roles::{
    AbilitySet, Error, Matrix, Problem, Qualification, Report, Robot, RoleAssigner, Task,
};

fn m(rows: &[&[f64]]) -> Matrix {
    Matrix::from_rows(rows, "test").unwrap()
}

/// Two robots, one "striker" task of one stage needing speed 0.5.
fn two_robots_one_task() -> Problem {
    let abilities = AbilitySet::new(["speed"]).unwrap();
    let striker = Task::new("striker", m(&[&[0.5]]));
    let robots = vec![
        Robot::new("a", vec![m(&[&[1.0]])]),
        Robot::new("b", vec![m(&[&[1.0]])]),
    ];
    Problem::new(abilities, vec![striker], robots).unwrap()
}

#[test]
fn hysteresis_keeps_the_current_robot_for_a_small_gain() {
    let problem = two_robots_one_task();
    let mut assigner = RoleAssigner::new(0.2).unwrap();
    let first = problem
        .evaluate(&|r, _| if r == 0 { 1.0 } else { 0.9 }, &|_, _| 0.0)
        .unwrap();
    assert_eq!(
        assigner.reassign(&problem, &first).unwrap().robot_of(0),
        Some(0)
    );
    // Sensor noise: b now looks 0.1 better; below the bonus, so a keeps the role.
    let noisy = problem
        .evaluate(&|r, _| if r == 0 { 0.9 } else { 1.0 }, &|_, _| 0.0)
        .unwrap();
    let kept = assigner.reassign(&problem, &noisy).unwrap();
    assert_eq!(kept.robot_of(0), Some(0));
    assert_eq!(
        kept.total_benefit(),
        0.9,
        "reported benefit is the real one, no bonus"
    );
    // Without hysteresis the role would flip.
    assert_eq!(noisy.assign(&problem).unwrap().robot_of(0), Some(1));
}

#[test]
fn hysteresis_switches_for_a_large_gain() {
    let problem = two_robots_one_task();
    let mut assigner = RoleAssigner::new(0.2).unwrap();
    let first = problem
        .evaluate(&|r, _| if r == 0 { 1.0 } else { 0.9 }, &|_, _| 0.0)
        .unwrap();
    assigner.reassign(&problem, &first).unwrap();
    let better = problem
        .evaluate(&|r, _| if r == 0 { 0.5 } else { 1.0 }, &|_, _| 0.0)
        .unwrap();
    assert_eq!(
        assigner.reassign(&problem, &better).unwrap().robot_of(0),
        Some(1)
    );
    assert_eq!(
        assigner.current(),
        &[("b".to_owned(), "striker".to_owned())]
    );
}

#[test]
fn hysteresis_drops_a_robot_that_became_unqualified() {
    let mut problem = two_robots_one_task();
    let mut assigner = RoleAssigner::new(10.0).unwrap();
    let evaluation = problem
        .evaluate(&|r, _| if r == 0 { 1.0 } else { 0.9 }, &|_, _| 0.0)
        .unwrap();
    assigner.reassign(&problem, &evaluation).unwrap();
    // Robot a's wheel breaks: speed 0.1 < 0.5. The large bonus must not keep it.
    problem.set_abilities(0, 0, m(&[&[0.1]])).unwrap();
    let evaluation = problem
        .evaluate(&|r, _| if r == 0 { 1.0 } else { 0.9 }, &|_, _| 0.0)
        .unwrap();
    assert_eq!(
        assigner
            .reassign(&problem, &evaluation)
            .unwrap()
            .robot_of(0),
        Some(1)
    );
}

#[test]
fn hysteresis_follows_robots_by_name_when_one_leaves() {
    let mut problem = two_robots_one_task();
    let mut assigner = RoleAssigner::new(0.5).unwrap();
    assigner.set_current(vec![("b".to_owned(), "striker".to_owned())]);
    assert!(problem.remove_robot("a"));
    let evaluation = problem.evaluate(&|_, _| 1.0, &|_, _| 0.0).unwrap();
    let assignment = assigner.reassign(&problem, &evaluation).unwrap();
    assert_eq!(assignment.robot_of(0), Some(0));
    assert_eq!(problem.robots()[0].name(), "b");
}

/// One task with two stages over (speed, kick); the robot is fast but kicks weakly.
fn fast_weak_kicker(qualification: Qualification, values: &[f64]) -> Problem {
    let abilities = AbilitySet::new(["speed", "kick"])
        .unwrap()
        .with_values(values)
        .unwrap();
    let task = Task::new("striker", m(&[&[0.5, 0.0], &[0.3, 0.6]]));
    let robot = Robot::new("a", vec![m(&[&[0.9, 0.0], &[0.9, 0.4]])]);
    Problem::new(abilities, vec![task], vec![robot])
        .unwrap()
        .with_qualification(qualification)
}

#[test]
fn componentwise_reading_fails_on_the_weak_ability_and_says_where() {
    let problem = fast_weak_kicker(Qualification::Componentwise, &[1.0, 1.0]);
    let evaluation = problem.evaluate(&|_, _| 2.0, &|_, _| 1.0).unwrap();
    let assignment = evaluation.assign(&problem).unwrap();
    assert!(assignment.pairs().is_empty());
    let report = Report::new(&problem, &evaluation, &assignment);
    let failed = report.explanations[0].tasks[0]
        .failed_requirement
        .clone()
        .unwrap();
    assert_eq!((failed.stage, failed.ability.as_deref()), (1, Some("kick")));
    assert_eq!((failed.required, failed.available), (0.6, 0.4));
    assert!(
        report
            .to_string()
            .contains("stage 1 needs kick 0.6, has 0.4"),
        "{report}"
    );
}

#[test]
fn weighted_sum_reading_of_eqs_1_to_4_lets_speed_make_up_for_kick() {
    // Stage 1: R = 0.9 + 0.4 = 1.3 >= T = 0.3 + 0.6 = 0.9 with c = (1, 1).
    let problem = fast_weak_kicker(Qualification::WeightedSum, &[1.0, 1.0]);
    let evaluation = problem.evaluate(&|_, _| 2.0, &|_, _| 1.0).unwrap();
    assert_eq!(evaluation.assign(&problem).unwrap().total_benefit(), 1.0);
    // With kicking worth 10 and speed 0.1: R = 0.09 + 4 < T = 0.03 + 6.
    let problem = fast_weak_kicker(Qualification::WeightedSum, &[0.1, 10.0]);
    let evaluation = problem.evaluate(&|_, _| 2.0, &|_, _| 1.0).unwrap();
    let entry = evaluation.entry(0, 0);
    let shortfall = entry.shortfall.unwrap();
    assert_eq!((shortfall.stage, shortfall.ability), (1, None));
    assert_eq!(entry.benefit, 0.0);
}

#[test]
fn eq_5_benefit_is_zero_when_reward_is_below_cost_even_if_qualified() {
    let problem = two_robots_one_task();
    let evaluation = problem
        .evaluate(&|_, _| 1.0, &|r, _| if r == 0 { 1.5 } else { 0.25 })
        .unwrap();
    assert_eq!(evaluation.entry(0, 0).shortfall, None);
    assert_eq!(evaluation.benefit(0, 0), 0.0);
    assert_eq!(evaluation.benefit(1, 0), 0.75);
    let report = Report::new(&problem, &evaluation, &evaluation.assign(&problem).unwrap());
    assert!(report.to_string().contains("reward < cost"), "{report}");
}

#[test]
fn eq_5_benefit_is_zero_when_unqualified_even_if_profitable() {
    let mut problem = two_robots_one_task();
    problem.set_abilities(1, 0, m(&[&[0.4]])).unwrap();
    let evaluation = problem.evaluate(&|_, _| 5.0, &|_, _| 1.0).unwrap();
    assert_eq!(evaluation.benefit(0, 0), 4.0);
    assert_eq!(evaluation.benefit(1, 0), 0.0);
}

#[test]
fn more_tasks_than_robots_and_more_robots_than_tasks_both_work() {
    let abilities = AbilitySet::new(["speed"]).unwrap();
    let task = |name: &str| Task::new(name, m(&[&[0.0]]));
    let robot = |name: &str, tasks: usize| Robot::new(name, vec![m(&[&[1.0]]); tasks]);
    let wide = Problem::new(
        abilities.clone(),
        vec![task("x"), task("y"), task("z")],
        vec![robot("a", 3)],
    )
    .unwrap();
    let evaluation = wide.evaluate(&|_, t| t as f64, &|_, _| 0.0).unwrap();
    assert_eq!(evaluation.assign(&wide).unwrap().task_of(0), Some(2));
    let tall = Problem::new(
        abilities,
        vec![task("x")],
        vec![robot("a", 1), robot("b", 1), robot("c", 1)],
    )
    .unwrap();
    let evaluation = tall.evaluate(&|r, _| r as f64, &|_, _| 0.0).unwrap();
    assert_eq!(evaluation.assign(&tall).unwrap().robot_of(0), Some(2));
}

#[test]
fn bad_problems_fail_before_any_work() {
    let abilities = AbilitySet::new(["speed", "kick"]).unwrap();
    let negative = Task::new("t", m(&[&[0.5, -1.0]]));
    assert!(matches!(
        Problem::new(abilities.clone(), vec![negative], vec![]),
        Err(Error::Negative { .. })
    ));
    let narrow = Task::new("t", m(&[&[0.5]]));
    assert!(matches!(
        Problem::new(abilities.clone(), vec![narrow], vec![]),
        Err(Error::Shape { .. })
    ));
    let task = Task::new("t", m(&[&[0.5, 0.5]]));
    let wrong_stages = Robot::new("a", vec![m(&[&[1.0, 1.0], &[1.0, 1.0]])]);
    let error = Problem::new(abilities, vec![task], vec![wrong_stages]).unwrap_err();
    assert!(
        error
            .to_string()
            .contains("robot \"a\" abilities for task \"t\""),
        "{error}"
    );
    assert!(RoleAssigner::new(f64::NAN).is_err());
}

#[test]
fn non_finite_cost_is_an_error_naming_robot_and_task() {
    let problem = two_robots_one_task();
    let error = problem.evaluate(&|_, _| 1.0, &|_, _| f64::NAN).unwrap_err();
    assert!(
        error
            .to_string()
            .contains("cost of robot \"a\" for task \"striker\""),
        "{error}"
    );
}
