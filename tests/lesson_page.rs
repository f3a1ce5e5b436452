//! The lessons' page logic, natively (`lesson::session`, `lesson::link`,
//! `lesson::builder`): commands open steps and return their scenes, runs are
//! recorded once, links open a step and fail with a message, a lesson built
//! from scenes exports and reopens to the same lesson, and the check kinds
//! offered are every kind but `all`.

use avi_playground::formats::presets;
use avi_playground::lesson::builder::{catalog, CHECK_KINDS};
use avi_playground::lesson::link::{self, LinkLesson};
use avi_playground::lesson::session::{CheckState, Command, Session};
use avi_playground::lesson::{bundled, outcome, Check, Lesson};

fn cmd(json: &str) -> Command {
    serde_json::from_str(json).unwrap()
}

#[test]
fn commands_open_steps_and_the_bar_follows() {
    let mut s = Session::default();
    let sc = presets::load("corridor").unwrap();
    let (load, reply) = s.run(cmd(r#"{"op": "show"}"#), &sc).unwrap();
    assert!(load.is_none() && reply.bar.is_none(), "no lesson open");
    let (load, reply) = s.run(cmd(r#"{"op": "open", "name": "paper", "step": 1}"#), &sc).unwrap();
    let lesson = bundled::load("paper").unwrap();
    assert_eq!(load.unwrap().file, lesson.scene(1).unwrap().file);
    let bar = reply.bar.unwrap();
    assert_eq!((bar.status.step, bar.status.of), (1, 8));
    assert_eq!(bar.check_state, Some(CheckState::Pending));
    assert_eq!(bar.link, "lesson=paper&step=2");
    let (load, reply) = s.run(cmd(r#"{"op": "go", "step": 0}"#), &sc).unwrap();
    assert_eq!(load.unwrap().file, lesson.scene(0).unwrap().file);
    assert_eq!(reply.bar.unwrap().check_state, None, "step 1 has no task");
    let e = s.run(cmd(r#"{"op": "go", "step": 8}"#), &sc).unwrap_err();
    assert_eq!(e, "step 9: the lesson has 8 steps");
    assert_eq!(s.bar().unwrap().status.step, 0, "a failed command changes nothing");
    let e = s.run(cmd(r#"{"op": "open", "name": "nope"}"#), &sc).unwrap_err();
    assert!(e.starts_with("no lesson named \"nope\""), "{e}");
    assert_eq!(s.bar().unwrap().status.lesson, lesson.file().title);
    let (load, reply) = s.run(cmd(r#"{"op": "close"}"#), &sc).unwrap();
    assert!(load.is_none() && reply.bar.is_none());
    assert!(serde_json::from_str::<Command>(r#"{"op": "fly"}"#).is_err());
}

#[test]
fn a_finished_run_is_recorded_once_and_compare_mode_records_both() {
    let lesson = bundled::load("paper").unwrap();
    let mut s = Session::default();
    let sc = lesson.scene(3).unwrap().clone();
    s.run(cmd(r#"{"op": "open", "name": "paper", "step": 3}"#), &sc).unwrap();
    let run_of = |sc: &avi_playground::formats::scenario::Scenario| (sc.clone(), outcome(sc).unwrap().reports);
    let bar = s.record(7, || vec![run_of(&sc)]).unwrap();
    assert_eq!(bar.check_state, Some(CheckState::Pending));
    assert_eq!(bar.status.task.as_ref().unwrap().runs, 1);
    assert!(s.record(7, || panic!("the same run is not read again")).is_none());
    // Compare mode: both runs, each under its controller: adaptive arrives sooner.
    let conv = sc.with_controller(avi_playground::sim::controller::ControllerKind::Conventional);
    let bar = s.record(8, || vec![run_of(&conv), run_of(&sc)]).unwrap();
    assert_eq!(bar.check_state, Some(CheckState::Passed), "{:?}", bar.status.task);
    assert!(!bar.status.task.unwrap().reveal.is_empty());
}

#[test]
fn the_solution_command_loads_the_opened_scene_with_the_run_done() {
    let lesson = bundled::load("paper").unwrap();
    let mut s = Session::default();
    let sc = lesson.scene(2).unwrap().clone();
    s.run(cmd(r#"{"op": "open", "name": "paper", "step": 2}"#), &sc).unwrap();
    let (load, _) = s.run(cmd(r#"{"op": "solution", "run": 0}"#), &sc).unwrap();
    assert_eq!(load.unwrap().file.params.sensing.security_zone, 0.5);
    assert!(s.run(cmd(r#"{"op": "solution", "run": 1}"#), &sc).unwrap_err().contains("the solution has 1 runs"));
}

#[test]
fn links_open_a_step_and_bad_links_say_what_is_wrong() {
    let (lesson, from, step) = link::decode("#lesson=grid&step=3").unwrap();
    assert_eq!((from, step, lesson.steps()), (LinkLesson::Bundled("grid".into()), 2, 4));
    assert_eq!(link::decode("http://x/#lesson=paper").unwrap().2, 0, "no step: the first");
    assert!(link::is_lesson_link("#lesson=paper&step=2") && !link::is_lesson_link("#v1.abc"));
    let bad = |l: &str| link::decode(l).unwrap_err();
    assert_eq!(bad("lesson=paper&step=9"), "step 9: the lesson has steps 1 to 8");
    assert_eq!(bad("lesson=paper&step=0"), "step 0: the lesson has steps 1 to 8");
    assert_eq!(bad("lesson=paper&step=two"), "step \"two\" is not a step number (1, 2, …)");
    assert!(bad("lesson=nope").starts_with("no lesson named \"nope\""));
    assert_eq!(bad("lesson="), "the lesson link names no lesson (lesson=…)");
    assert!(bad("lesson=paper&x=1").contains("a part \"x=1\""));
    assert!(bad("lesson=L1.@@").starts_with("the lesson link is damaged: character 0"));
    let file = bundled::load("grid").unwrap().file().clone();
    let whole = link::encode(&LinkLesson::Packed(file.clone()), 1);
    assert!(whole.starts_with("lesson=L1.") && whole.ends_with("&step=2"));
    let (back, _, k) = link::decode(&whole).unwrap();
    assert_eq!((back.file(), k), (&file, 1));
    let cut = &whole[..whole.len() / 2];
    assert!(bad(cut).starts_with("the lesson link is damaged"), "{}", bad(cut));
}

#[test]
fn a_lesson_built_from_scenes_exports_and_reopens_the_same() {
    let mut s = Session::default();
    let sim1 = presets::load("paper-sim1").unwrap();
    let step = |title: &str, check: Option<&str>| {
        let task = check.map_or(String::new(), |c| {
            format!(r#", "task": {{"text": "Do it.", "check": {c}, "keep": ["map"], "reveal": "Done."}}"#)
        });
        cmd(&format!(r#"{{"op": "add_step", "step": {{"title": "{title}", "text": "A *first* look."{task}}}}}"#))
    };
    let (_, r) = s.run(step("Look", None), &sim1).unwrap();
    assert!(r.note.is_none() && r.draft.steps.len() == 1);
    // A check that already holds is kept, and said to be a statement.
    let (_, r) = s.run(step("Arrives", Some(r#"{"kind": "arrives", "robot": 0}"#)), &sim1).unwrap();
    assert!(r.note.unwrap().contains("statement"));
    // An edited scene goes inline; a check that fails as it opens is a task.
    let mut edited = sim1.clone();
    edited.file.params.sensing.security_zone = 0.5;
    let c = r#"{"kind": "cross_track_under", "robot": 0, "max_m": 0.01}"#;
    let (_, r) = s.run(step("Edited", Some(c)), &edited).unwrap();
    assert!(r.note.is_none());
    let e = s.run(step("Bad", Some(r#"{"kind": "arrives", "robot": 5}"#)), &sim1).unwrap_err();
    assert_eq!(e, "step 4: task.check.robot: 5, but the scene has 1 robot");
    assert!(s.run(step(" ", None), &sim1).unwrap_err().contains("title"));
    s.run(cmd(r#"{"op": "set_title", "title": "Mine"}"#), &sim1).unwrap();
    let (_, r) = s.run(cmd(r#"{"op": "export"}"#), &sim1).unwrap();
    let export = r.export.unwrap();
    let lesson = Lesson::from_json(&export.json).unwrap();
    assert_eq!((lesson.file().title.as_str(), lesson.steps()), ("Mine", 3));
    assert!(export.json.contains(r#""preset": "paper-sim1""#), "an unedited preset stays a preset");
    assert_eq!(lesson.scene(2).unwrap().file, edited.file, "an edited scene goes inline");
    assert_eq!(link::decode(&export.link).unwrap().0.file(), lesson.file());
    // Reopened as a file: the same lesson, the statement shown as one.
    let mut other = Session::default();
    other.run(Command::OpenFile { text: export.json.clone() }, &sim1).unwrap();
    let (_, r) = other.run(cmd(r#"{"op": "go", "step": 1}"#), &sim1).unwrap();
    let bar = r.bar.unwrap();
    assert_eq!(bar.check_state, Some(CheckState::Statement));
    assert!(!bar.status.task.unwrap().reveal.is_empty(), "a statement shows its reveal");
    let bad = other.run(Command::OpenFile { text: "{\"lesson\": 1}".into() }, &sim1).unwrap_err();
    assert!(bad.starts_with("this file is not a valid lesson: "), "{bad}");
    // The page's autosave of the draft gives it back.
    let mut reloaded = Session::default();
    let (_, r) = reloaded.run(Command::LoadDraft { text: export.json.clone() }, &sim1).unwrap();
    assert_eq!((r.draft.title.as_str(), r.draft.steps.len()), ("Mine", 3));
    let (_, again) = reloaded.run(cmd(r#"{"op": "export"}"#), &sim1).unwrap();
    assert_eq!(again.export.unwrap().json, export.json);
    // Resuming a lesson keeps the scene on screen.
    let (load, r) = reloaded.run(Command::Resume { fragment: "lesson=paper&step=4".into() }, &sim1).unwrap();
    assert!(load.is_none());
    assert_eq!(r.bar.unwrap().status.step, 3);
    s.run(cmd(r#"{"op": "remove_step", "step": 0}"#), &sim1).unwrap();
    let (_, r) = s.run(cmd(r#"{"op": "clear_draft"}"#), &sim1).unwrap();
    assert!(r.draft.steps.is_empty());
    assert!(s.run(cmd(r#"{"op": "export"}"#), &sim1).unwrap_err().contains("no steps"));
}

/// The kind of a check (exhaustive: a new kind fails to compile here until it is listed or left out).
fn kind(c: &Check) -> Option<&'static str> {
    Some(match c {
        Check::Arrives { .. } => "arrives",
        Check::AllArrive { .. } => "all_arrive",
        Check::DoesNotArrive { .. } => "does_not_arrive",
        Check::Collides { .. } => "collides",
        Check::CrossTrackUnder { .. } => "cross_track_under",
        Check::Sooner { .. } => "sooner",
        Check::RemediesMatter { .. } => "remedies_matter",
        Check::PathLonger { .. } => "path_longer",
        Check::NoExcursion { .. } => "no_excursion",
        Check::ClearanceUnder { .. } => "clearance_under",
        Check::All { .. } => return None,
    })
}

#[test]
fn the_check_list_is_every_kind_but_all_and_each_form_makes_its_check() {
    use avi_playground::lesson::builder::FieldKind;
    let mut seen = vec![];
    for k in CHECK_KINDS {
        let mut v = serde_json::json!({ "kind": k.kind });
        for f in k.fields.iter().filter(|f| !f.optional) {
            v[f.name] = match f.kind {
                FieldKind::Robot => 0.into(),
                FieldKind::Metres | FieldKind::Seconds => 1.5.into(),
                FieldKind::Controller => "adaptive".into(),
            };
        }
        let c: Check = serde_json::from_value(v.clone()).unwrap_or_else(|e| panic!("{}: {e}", k.kind));
        assert_eq!(kind(&c), Some(k.kind));
        // Every optional field is one the check reads.
        for f in k.fields.iter().filter(|f| f.optional) {
            v[f.name] = if f.kind == FieldKind::Controller { "conventional".into() } else { 2.into() };
        }
        serde_json::from_value::<Check>(v).unwrap_or_else(|e| panic!("{} with its optional fields: {e}", k.kind));
        seen.push(k.kind);
    }
    seen.sort();
    let mut want = vec![
        "arrives",
        "all_arrive",
        "does_not_arrive",
        "collides",
        "cross_track_under",
        "sooner",
        "remedies_matter",
        "path_longer",
        "no_excursion",
        "clearance_under",
    ];
    want.sort();
    assert_eq!(seen, want);
    let cat = catalog();
    assert_eq!(cat.lessons.iter().map(|l| l.name).collect::<Vec<_>>(), bundled::names());
    assert_eq!(cat.controllers, ["adaptive", "conventional", "goal_attracted"]);
}

#[test]
fn the_map_condition_sees_cells_painted_on_the_page() {
    use avi_playground::edit::editor::{Editor, Layer};
    use avi_playground::lesson::{outcome_of, Given, Part};
    let lesson = bundled::load("grid").unwrap();
    let opened = lesson.scene(2).unwrap().clone();
    let keep = Given::Unchanged { part: Part::Map };
    let mut ed = Editor::new(opened.clone());
    assert_eq!(keep.holds(&outcome_of(ed.scenario(), vec![]), &opened), Ok(()));
    assert!(ed.paint(Layer::Known, 3.0, 2.0, 2.0, true).unwrap() > 0, "cells painted");
    let e = keep.holds(&outcome_of(ed.scenario(), vec![]), &opened).unwrap_err();
    assert!(e.starts_with("the map changed"), "{e}");
}
