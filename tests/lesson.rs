//! Lessons (`avi_playground::lesson`): the bundled lessons load, every task
//! is a task (its check fails on the step as it opens) and can be done (its
//! solution makes the check pass); the file's checks name the field; the
//! state of a lesson being followed.

use avi_playground::lesson::{bundled, Check, Lesson, LessonState, Outcome, Run};

#[test]
fn every_bundled_lesson_loads_and_every_task_fails_as_opened_and_passes_when_done() {
    let mut tasks = 0;
    for name in bundled::names() {
        let lesson = bundled::load(name).unwrap();
        for (k, step) in lesson.file().steps.iter().enumerate() {
            let Some(task) = &step.task else { continue };
            tasks += 1;
            let at = format!("lesson {name}, step {k} ({})", step.title);
            assert_eq!(lesson.statement(k).unwrap(), Some(false), "{at}: the check holds with no action");
            let (opened, sc) = (lesson.opened_outcomes(k).unwrap(), lesson.scene(k).unwrap());
            assert!(task.evaluate(&opened, sc).is_err(), "{at}");
            let solved = lesson.solved_outcomes(k).unwrap();
            assert_eq!(task.evaluate(&solved, sc), Ok(()), "{at}: the solution does not pass");
            assert!(!task.solution.is_empty(), "{at}: a task shows how it is done");
        }
    }
    assert_eq!(tasks, 8, "tasks of the bundled lessons");
    assert_eq!(bundled::load("paper").unwrap().steps(), 8);
}

#[test]
fn a_check_that_holds_with_no_action_is_a_statement() {
    let text = r#"{"lesson": 1, "title": "t", "steps": [
        {"title": "a", "scene": {"preset": "paper-sim1"}, "text": "x",
         "task": {"text": "y", "check": {"kind": "arrives", "robot": 0}, "reveal": "z"}},
        {"title": "b", "scene": {"preset": "paper-sim1"}, "text": "x"}]}"#;
    let lesson = Lesson::from_json(text).unwrap();
    assert_eq!(lesson.statement(0).unwrap(), Some(true), "robot 0 arrives as written");
    assert_eq!(lesson.statement(1).unwrap(), None, "no task");
}

fn err(text: &str) -> String {
    Lesson::from_json(text).unwrap_err()
}

fn one_task(check: &str, solution: &str) -> String {
    format!(
        r#"{{"lesson": 1, "title": "t", "steps": [{{"title": "a", "scene": {{"preset": "paper-sim1"}}, "text": "x",
        "task": {{"text": "y", "check": {check}, "reveal": "z", "solution": {solution}}}}}]}}"#
    )
}

#[test]
fn bad_files_get_a_message_that_names_the_field() {
    assert_eq!(
        err(r#"{"lesson": 2, "title": "t", "steps": []}"#),
        "lesson: version 2 is not supported (this build reads 1)"
    );
    assert!(err(r#"{"lesson": 1, "title": "t", "steps": [], "extra": 1}"#).contains("unknown field `extra`"));
    assert_eq!(err(r#"{"lesson": 1, "title": "t", "steps": []}"#), "steps: 0 steps, between 1 and 64 wanted");
    let e = err(r#"{"lesson": 1, "title": "t", "steps": [{"title": "a", "scene": {"preset": "nope"}, "text": "x"}]}"#);
    assert!(e.starts_with("steps[0].scene.preset: no preset named \"nope\""), "{e}");
    let e = err(
        r#"{"lesson": 1, "title": "t", "steps": [{"title": "a", "scene": {"inline": {"version": 1}}, "text": "x"}]}"#,
    );
    assert!(e.starts_with("steps[0].scene.inline."), "{e}");
    let e =
        err(r#"{"lesson": 1, "title": "t", "steps": [{"title": "a", "scene": {"preset": "corridor"}, "text": 5}]}"#);
    assert!(e.starts_with("steps[0].text: invalid type"), "{e}");
    assert_eq!(
        err(&one_task(r#"{"kind": "arrives", "robot": 3}"#, "[]")),
        "steps[0].task.check.robot: 3, but the scene has 1 robot"
    );
    let e = err(&one_task(r#"{"kind": "sooner", "robot": 0, "faster": "adaptive", "slower": "nobody"}"#, "[]"));
    assert!(e.starts_with("steps[0].task.check: ") && e.contains("nobody"), "{e}");
    let e = err(&one_task(r#"{"kind": "fly", "robot": 0}"#, "[]"));
    assert!(e.starts_with("steps[0].task.check.kind: unknown variant `fly`, expected one of `arrives`"), "{e}");
    assert_eq!(
        err(&one_task(r#"{"kind": "clearance_under", "robot": 0, "max_m": -1}"#, "[]")),
        "steps[0].task.check.max_m: -1 is not a finite number of at least 0"
    );
    let e = err(&one_task(r#"{"kind": "collides", "robot": 0}"#, r#"[{"set": {"warp": "9"}}]"#));
    assert_eq!(e, "steps[0].task.solution[0].set.warp: no such parameter");
    let e = err(&one_task(r#"{"kind": "collides", "robot": 0}"#, r#"[{"patch": {"robots": []}}]"#));
    assert!(e.starts_with("steps[0].task.solution[0].patch: "), "{e}");
    let long = "x".repeat(4001);
    let e = err(&format!(
        r#"{{"lesson": 1, "title": "t", "steps": [{{"title": "a", "scene": {{"preset": "corridor"}}, "text": "{long}"}}]}}"#
    ));
    assert_eq!(e, "steps[0].text: 4001 characters, at most 4000");
}

#[test]
fn an_exported_lesson_reloads_to_the_same_file() {
    for name in bundled::names() {
        let lesson = bundled::load(name).unwrap();
        assert_eq!(Lesson::from_json(&lesson.to_json()).unwrap().file(), lesson.file(), "{name}");
    }
}

#[test]
fn following_a_lesson_records_runs_and_keeps_a_pass() {
    let lesson = bundled::load("paper").unwrap();
    let opened = lesson.opened_outcomes(3).unwrap();
    let solved: Vec<Outcome> = lesson.solved_outcomes(3).unwrap();
    let mut st = LessonState::new(lesson, 0);
    assert!(st.backward().is_err(), "before the first step");
    assert_eq!(st.status().task, None, "step 0 has no task");
    st.open(3).unwrap();
    let s = st.record(opened[0].clone());
    let task = s.task.unwrap();
    assert!(!task.passed && task.reveal.is_empty());
    assert_eq!(task.missing.as_deref(), Some("no run with the conventional controller yet"));
    assert_eq!(task.check, "robot 0 arrives sooner with adaptive than with conventional");
    let s = st.record(solved.last().unwrap().clone());
    let task = s.task.unwrap();
    assert!(task.passed && !task.reveal.is_empty() && task.missing.is_none(), "{task:?}");
    assert_eq!((s.step, s.of), (3, 8));
    // Leaving and coming back forgets the runs but keeps the pass.
    st.forward().unwrap();
    st.backward().unwrap();
    let task = st.status().task.unwrap();
    assert!(task.passed && task.runs == 0);
    assert!(st.open(8).is_err());
}

#[test]
fn checks_explain_what_is_missing() {
    let lesson = bundled::load("paper").unwrap();
    let runs = lesson.opened_outcomes(0).unwrap();
    let c = Check::CrossTrackUnder { robot: 0, max_m: 0.1 };
    assert_eq!(c.evaluate(&runs).unwrap_err(), "robot 0's cross-track error reached 0.623 m");
    assert_eq!(Check::Collides { robot: 0 }.evaluate(&[]).unwrap_err(), "no run yet: play the scene to its end");
    let c = Check::Arrives { robot: 0, min_clearance_m: Some(0.5), within_s: None, controller: None };
    assert_eq!(c.evaluate(&runs).unwrap_err(), "robot 0 came within 0.231 m (at least 0.5 m wanted)");
    let c = Check::Arrives { robot: 0, min_clearance_m: None, within_s: Some(40.0), controller: None };
    assert_eq!(c.evaluate(&runs).unwrap_err(), "robot 0 arrived at 50.9 s, after 40 s");
}

#[test]
fn the_reveals_claims_hold_on_their_scenes() {
    let lesson = bundled::load("paper").unwrap();
    let person = lesson.scene(4).unwrap();
    let late = &lesson.file().steps[4].task.as_ref().unwrap().solution[0];
    let run = |set: &[(&str, &str)]| {
        let mut r = late.clone();
        r.set = set.iter().map(|(a, b)| (a.to_string(), b.to_string())).collect();
        avi_playground::lesson::outcome(&avi_playground::lesson::apply(person, &r).unwrap()).unwrap().reports[0]
            .collisions
    };
    assert!(run(&[]) > 0, "the late person walks into the robot");
    assert!(run(&[("crossing_yield", "4")]) > 0, "with the paper's seven rays the yield sees it too late");
    assert_eq!(run(&[("crossing_yield", "4"), ("scan", "full360")]), 0, "with 360 rays the robot stops in time");
    // Many robots: robots 0 and 2 stop with conventional.
    let many = lesson.solved_outcomes(5).unwrap();
    let stopped: Vec<usize> = many.last().unwrap().reports.iter().filter(|r| !r.reached_goal).map(|r| r.id).collect();
    assert_eq!(stopped, [0, 2]);
}

#[test]
fn a_task_passes_only_for_the_action_it_asks_for() {
    let grid = bundled::load("grid").unwrap();
    let sc = grid.scene(2).unwrap();
    let task = grid.file().steps[2].task.as_ref().unwrap();
    let mut runs = grid.opened_outcomes(2).unwrap();
    // Painting the gap shut makes the path longer too, but this step asks for the margin.
    let paint = &grid.file().steps[0].task.as_ref().unwrap().solution[0];
    runs.push(avi_playground::lesson::outcome(&avi_playground::lesson::apply(sc, paint).unwrap()).unwrap());
    let e = task.evaluate(&runs, sc).unwrap_err();
    assert!(e.starts_with("inflation_margin was 0.05 (at least 0.25 wanted)"), "{e}");
    let paper = bundled::load("paper").unwrap();
    let (sc, task) = (paper.scene(2).unwrap(), paper.file().steps[2].task.as_ref().unwrap());
    let moved = Run {
        patch: Some(
            serde_json::json!({"unknown_obstacles": [{"box": [3.8, 3.0, 4.2, 3.45]}, {"box": [1.5, 1.0, 1.6, 1.1]}]}),
        ),
        set: [("security_zone".to_string(), "0.5".to_string())].into(),
        ..Default::default()
    };
    let runs = vec![avi_playground::lesson::outcome(&avi_playground::lesson::apply(sc, &moved).unwrap()).unwrap()];
    let e = task.evaluate(&runs, sc).unwrap_err();
    assert!(e.starts_with("the obstacles changed"), "{e}");
}
