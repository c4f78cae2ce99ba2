//! Whole decks run against a recording host: control flow, substitution, errors.

use std::cell::Cell;
use std::fs;
use std::path::Path;

use eepa_deck::{
    Command, CommandLine, DeckError, Echo, EvalContext, Finish, Host, Interpreter, Location,
    Variables,
};

/// Engine state visible to formulas: `step` advances with `run N`.
#[derive(Default)]
struct Engine {
    step: Cell<f64>,
}

impl EvalContext for Engine {
    fn thermo_keyword(&self, name: &str) -> Result<f64, String> {
        match name {
            "step" => Ok(self.step.get()),
            _ => Err(format!("unknown thermo keyword '{name}'")),
        }
    }
    fn compute_value(&self, id: &str, _indices: &[usize]) -> Result<f64, String> {
        Err(format!("Invalid compute ID '{id}'"))
    }
    fn fix_value(&self, id: &str, _indices: &[usize]) -> Result<f64, String> {
        Err(format!("Invalid fix ID '{id}'"))
    }
    fn group_function(&self, name: &str, _args: &[String]) -> Result<f64, String> {
        Err(format!("no group function {name}"))
    }
}

/// Records every command the interpreter hands over, plus print/echo/log output.
#[derive(Default)]
struct Recorder {
    commands: Vec<String>,
    locations: Vec<Location>,
    texts: Vec<String>,
    printed: String,
    echoed: Vec<(String, Echo)>,
    logs: Vec<(Option<String>, bool)>,
    engine: Engine,
}

impl Host for Recorder {
    fn command(&mut self, command: &Command, _variables: &mut Variables) -> Result<(), String> {
        if command.name == "fix" && command.args.get(2).map(String::as_str) == Some("foo") {
            return Err("unknown fix style 'foo'".into());
        }
        if command.name == "run" {
            let steps: f64 = command.args[0]
                .parse()
                .map_err(|_| "Illegal run command".to_string())?;
            self.engine.step.set(self.engine.step.get() + steps);
        }
        let mut words = vec![command.name.clone()];
        words.extend(command.args.iter().cloned());
        self.commands.push(words.join(" "));
        self.locations.push(command.location.clone());
        self.texts.push(command.text.clone());
        Ok(())
    }
    fn print(&mut self, text: &str) {
        self.printed.push_str(text);
    }
    fn echo(&mut self, line: &str, to: Echo) {
        self.echoed.push((line.to_string(), to));
    }
    fn log(&mut self, file: Option<&str>, append: bool) -> Result<(), String> {
        self.logs.push((file.map(String::from), append));
        Ok(())
    }
    fn eval_context(&self) -> &dyn EvalContext {
        &self.engine
    }
}

fn run(deck: &str) -> (Recorder, Result<Finish, DeckError>) {
    let mut host = Recorder::default();
    let result = Interpreter::new().run_str("in.test", deck, &mut host);
    (host, result)
}

fn run_ok(deck: &str) -> Recorder {
    let (host, result) = run(deck);
    result.unwrap();
    host
}

fn run_err(deck: &str) -> String {
    let (_, result) = run(deck);
    result.unwrap_err().to_string()
}

#[test]
fn substitution_forms_reach_the_host_substituted() {
    let host = run_ok(
        "variable a index 7\nvariable long string hello\nvariable half equal 1/2\n\
         cmd $a ${long} ${half} $(2*v_a) $(v_a/4)\n",
    );
    assert_eq!(host.commands, ["cmd 7 hello 0.5 14 1.75"]);
}

#[test]
fn quotes_prevent_substitution_at_parse_time() {
    let host = run_ok("variable a index 7\ncmd \"${a}\" '$a' $a\n");
    assert_eq!(host.commands, ["cmd ${a} $a 7"]);
}

#[test]
fn substituted_value_with_spaces_splits_into_words() {
    let host = run_ok("variable w string \"x y\"\ncmd ${w}\n");
    assert_eq!(host.commands, ["cmd x y"]);
}

#[test]
fn continuation_lines_form_one_command_at_the_first_line() {
    let host = run_ok("a\ncmd one &\n    two &\n three\nb\n");
    assert_eq!(host.commands, ["a", "cmd one two three", "b"]);
    let lines: Vec<usize> = host
        .locations
        .iter()
        .map(|location| location.line)
        .collect();
    assert_eq!(lines, [1, 2, 5]);
}

#[test]
fn comments_and_blank_lines_are_skipped() {
    let host = run_ok("# header\n\n   \ncmd 1 # trailing\ncmd \"# kept\"\n");
    assert_eq!(host.commands, ["cmd 1", "cmd # kept"]);
}

#[test]
fn command_line_index_variable_is_not_overridden() {
    let line = CommandLine::parse(["-var", "T", "300"]).unwrap();
    let mut interpreter = Interpreter::new();
    line.configure(&mut interpreter).unwrap();
    let mut host = Recorder::default();
    interpreter
        .run_str("in.t", "variable T index 100\ncmd ${T}\n", &mut host)
        .unwrap();
    assert_eq!(host.commands, ["cmd 300"]);
}

#[test]
fn loop_body_runs_exactly_n_times_and_exhausted_next_skips_jump() {
    let deck = "variable i loop 3\nlabel loop\nbody $i\nnext i\njump SELF loop\nafter\n";
    let host = run_ok(deck);
    assert_eq!(host.commands, ["body 1", "body 2", "body 3", "after"]);
}

#[test]
fn index_loop_over_values() {
    let deck = "variable d index 0.1 0.2 0.5\nlabel top\nbody ${d}\nnext d\njump SELF top\n";
    assert_eq!(run_ok(deck).commands, ["body 0.1", "body 0.2", "body 0.5"]);
}

#[test]
fn nested_loops_run_inner_times_outer() {
    let deck = "\
variable o loop 2
label outer
variable n loop 3
label inner
body $o $n
next n
jump SELF inner
next o
jump SELF outer
";
    let host = run_ok(deck);
    assert_eq!(
        host.commands,
        ["body 1 1", "body 1 2", "body 1 3", "body 2 1", "body 2 2", "body 2 3"]
    );
}

#[test]
fn skipped_jump_flag_waits_for_the_next_jump_command() {
    // The exhausted `next` swallows the first jump that follows, however far away.
    let deck = "variable i index a\nnext i\nmiddle\njump SELF nowhere\nend\n";
    assert_eq!(run_ok(deck).commands, ["middle", "end"]);
}

#[test]
fn label_scan_skips_commands_and_does_not_substitute() {
    let deck = "jump SELF here\ncmd ${undefined}\ncmd 'unused'\nlabel here\ncmd done\n";
    assert_eq!(run_ok(deck).commands, ["cmd done"]);
}

#[test]
fn missing_label_is_an_error_at_the_jump() {
    let error = run_err("cmd a\njump SELF nowhere\ncmd b\n");
    assert_eq!(
        error,
        "ERROR: in.test:2: jump: Label wasn't found in input script: 'nowhere'"
    );
}

#[test]
fn if_then_elif_else_pick_one_branch() {
    let deck = "\
variable x index 2
if \"${x} == 1\" then \"cmd one\" elif \"${x} == 2\" \"cmd two\" \"cmd two-b\" else \"cmd other\"
if \"${x} > 5\" then \"cmd big\" else \"cmd small\"
if \"${x} < 5\" then \"cmd yes\"
if \"${x} > 5\" then \"cmd no\"
";
    assert_eq!(
        run_ok(deck).commands,
        ["cmd two", "cmd two-b", "cmd small", "cmd yes"]
    );
}

#[test]
fn if_with_jump_drives_a_loop_and_skips_rest_of_branch() {
    let deck = "\
variable n loop 10
label again
body $n
if \"$n < 3\" then \"next n\" \"jump SELF again\" \"cmd never\"
cmd after
";
    assert_eq!(
        run_ok(deck).commands,
        ["body 1", "body 2", "body 3", "cmd after"]
    );
}

#[test]
fn if_branch_commands_are_substituted_when_run() {
    let deck = "variable a index 5\nif \"1\" then \"cmd ${a}\" 'print \"a is $a\"'\n";
    let host = run_ok(deck);
    assert_eq!(host.commands, ["cmd 5"]);
    assert_eq!(host.printed, "a is 5\n");
}

#[test]
fn if_elif_chain_all_false_without_else_is_illegal_in_3_8() {
    let error = run_err("if \"0\" then \"cmd a\" elif \"0\" \"cmd b\"\n");
    assert!(
        error.starts_with("ERROR: in.test:1: if: Illegal if command"),
        "{error}"
    );
}

#[test]
fn if_condition_with_arithmetic_is_invalid_boolean_syntax() {
    let error = run_err("cmd a\nif \"1+1 > 1\" then \"cmd b\"\n");
    assert_eq!(
        error,
        "ERROR: in.test:2: if: Invalid Boolean syntax in if command '1+1 > 1' at column 2"
    );
    // The usual workaround: compute with $() first.
    assert_eq!(
        run_ok("if \"$(1+1) > 1\" then \"cmd b\"\n").commands,
        ["cmd b"]
    );
}

#[test]
fn if_condition_with_strings_is_invalid_in_3_8() {
    let error = run_err("variable s string yes\nif \"${s} == yes\" then \"cmd b\"\n");
    assert!(
        error.contains("Invalid Boolean syntax in if command 'yes == yes'"),
        "{error}"
    );
}

#[test]
fn wrong_argument_counts_are_errors_with_location() {
    let cases = [
        (
            "variable a\n",
            "ERROR: in.test:1: variable: Illegal variable command",
        ),
        (
            "variable a equal\n",
            "ERROR: in.test:1: variable: Illegal variable command",
        ),
        ("jump\n", "ERROR: in.test:1: jump: Illegal jump command"),
        (
            "jump SELF a b\n",
            "ERROR: in.test:1: jump: Illegal jump command",
        ),
        (
            "if \"1\" then\n",
            "ERROR: in.test:1: if: Illegal if command",
        ),
        (
            "if \"1\" \"cmd\" x\n",
            "ERROR: in.test:1: if: Illegal if command: expected 'then'",
        ),
        (
            "if \"0\" then \"cmd\" else\n",
            "ERROR: in.test:1: if: Illegal if command",
        ),
        ("next\n", "ERROR: in.test:1: next: Illegal next command"),
        (
            "next nope\n",
            "ERROR: in.test:1: next: Invalid variable 'nope' in next command",
        ),
        ("label\n", "ERROR: in.test:1: label: Illegal label command"),
        ("echo\n", "ERROR: in.test:1: echo: Illegal echo command"),
        (
            "echo loud\n",
            "ERROR: in.test:1: echo: Illegal echo command",
        ),
        (
            "include\n",
            "ERROR: in.test:1: include: Illegal include command",
        ),
        ("print\n", "ERROR: in.test:1: print: Illegal print command"),
        (
            "print hi screen maybe\n",
            "ERROR: in.test:1: print: Illegal print command",
        ),
        ("log a b\n", "ERROR: in.test:1: log: Illegal log command"),
        ("quit now\n", "ERROR: in.test:1: quit: Illegal quit command"),
    ];
    for (deck, expected) in cases {
        let error = run_err(deck);
        assert!(error.starts_with(expected), "{deck:?}: {error}");
    }
}

#[test]
fn host_errors_carry_file_line_and_command() {
    let error = run_err("cmd a\n\nfix 1 all foo\n");
    assert_eq!(error, "ERROR: in.test:3: fix: unknown fix style 'foo'");
}

#[test]
fn errors_inside_if_report_the_if_line_and_inner_command() {
    let error = run_err("cmd\nif \"1\" then \"fix 1 all foo\"\n");
    assert_eq!(error, "ERROR: in.test:2: fix: unknown fix style 'foo'");
}

#[test]
fn expression_errors_name_formula_and_column() {
    let error = run_err("variable r equal 1/(1-1)\ncmd ${r}\n");
    assert_eq!(
        error,
        "ERROR: in.test:2: cmd: Divide by 0 in variable formula '1/(1-1)' at column 2 (via v_r)"
    );
    let error = run_err("cmd $(foo(2))\n");
    assert_eq!(error, "ERROR: in.test:1: cmd: Invalid math/group/special function 'foo()' in variable formula 'foo(2)' at column 1");
    let error = run_err("cmd ${nope}\n");
    assert_eq!(
        error,
        "ERROR: in.test:1: cmd: Substitution for illegal variable 'nope'"
    );
}

#[test]
fn unbalanced_quotes_are_line_errors() {
    assert_eq!(
        run_err("cmd \"open\n"),
        "ERROR: in.test:1: cmd: Unbalanced quotes in input line"
    );
    assert_eq!(
        run_err("\"open\n"),
        "ERROR: in.test:1: Unbalanced quotes in input line"
    );
}

#[test]
fn equal_variables_are_evaluated_lazily() {
    let deck = "variable s equal step*2\ncmd ${s}\nrun 10\ncmd ${s}\nprint \"s=${s}\"\nrun 5\nprint \"s=$(v_s)\"\n";
    let host = run_ok(deck);
    assert_eq!(host.commands, ["cmd 0", "run 10", "cmd 20", "run 5"]);
    assert_eq!(host.printed, "s=20\ns=30\n");
}

#[test]
fn print_options_file_append_screen_newline() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("out.txt");
    let path = file.display();
    let deck = format!(
        "print first file {path}\nprint second append {path} screen no\nprint \"no newline\" newline no\n"
    );
    let host = run_ok(&deck);
    assert_eq!(fs::read_to_string(&file).unwrap(), "first\nsecond\n");
    assert_eq!(host.printed, "first\nno newline");
}

#[test]
fn include_runs_the_file_then_returns() {
    let dir = tempfile::tempdir().unwrap();
    let inner = dir.path().join("in.inner");
    fs::write(&inner, "variable v index inner\ncmd from ${v}\n").unwrap();
    let deck = format!(
        "cmd before\ninclude {}\ncmd after ${{v}}\n",
        inner.display()
    );
    let host = run_ok(&deck);
    assert_eq!(
        host.commands,
        ["cmd before", "cmd from inner", "cmd after inner"]
    );
    assert_eq!(
        host.locations[1],
        Location::new(inner.display().to_string(), 2)
    );
}

#[test]
fn include_errors_report_the_included_file() {
    let dir = tempfile::tempdir().unwrap();
    let inner = dir.path().join("in.inner");
    fs::write(&inner, "cmd ok\nfix 1 all foo\n").unwrap();
    let error = run_err(&format!("include {}\n", inner.display()));
    assert_eq!(
        error,
        format!("ERROR: {}:2: fix: unknown fix style 'foo'", inner.display())
    );
    let missing = run_err("include /nonexistent/in.none\n");
    assert!(
        missing.starts_with(
            "ERROR: in.test:1: include: Cannot open input script /nonexistent/in.none"
        ),
        "{missing}"
    );
}

#[test]
fn include_inside_if_is_refused() {
    let error = run_err("if \"1\" then \"include x\"\n");
    assert_eq!(
        error,
        "ERROR: in.test:1: include: Cannot use include command within an if command"
    );
}

#[test]
fn self_including_file_hits_the_depth_limit() {
    let dir = tempfile::tempdir().unwrap();
    let deck = dir.path().join("in.self");
    fs::write(&deck, format!("include {}\n", deck.display())).unwrap();
    let mut host = Recorder::default();
    let error = Interpreter::new()
        .run_file(&deck, &mut host)
        .unwrap_err()
        .to_string();
    assert!(
        error.contains("include files nested deeper than"),
        "{error}"
    );
}

#[test]
fn jump_to_another_file_and_label() {
    let dir = tempfile::tempdir().unwrap();
    let other = dir.path().join("in.other");
    fs::write(&other, "cmd skipped\nlabel start\ncmd other\n").unwrap();
    let deck = format!("cmd main\njump {} start\ncmd never\n", other.display());
    assert_eq!(run_ok(&deck).commands, ["cmd main", "cmd other"]);
}

#[test]
fn run_file_uses_the_given_path_in_messages() {
    let dir = tempfile::tempdir().unwrap();
    let deck = dir.path().join("in.deck");
    fs::write(
        &deck,
        "variable i loop 2\nlabel l\ncmd $i\nnext i\njump SELF l\nfix 1 all foo\n",
    )
    .unwrap();
    let mut host = Recorder::default();
    let error = Interpreter::new().run_file(&deck, &mut host).unwrap_err();
    assert_eq!(host.commands, ["cmd 1", "cmd 2"]);
    assert_eq!(
        error.to_string(),
        format!("ERROR: {}:6: fix: unknown fix style 'foo'", deck.display())
    );
    assert_eq!(error.location().map(|location| location.line), Some(6));
    let missing = Interpreter::new()
        .run_file(Path::new("/nonexistent/in.x"), &mut host)
        .unwrap_err();
    assert!(missing
        .to_string()
        .starts_with("ERROR: cannot open input script /nonexistent/in.x"));
}

#[test]
fn echo_modes_send_lines_to_host() {
    let host = run_ok("cmd a\necho both\nvariable x index 3\ncmd $x\necho none\ncmd c\n");
    let lines: Vec<&str> = host.echoed.iter().map(|(line, _)| line.as_str()).collect();
    // Default is the log; substitutions are echoed as partial lines, as LIGGGHTS does.
    assert_eq!(
        lines,
        [
            "cmd a",
            "echo both",
            "variable x index 3",
            "cmd $x",
            "cmd 3",
            "echo none"
        ]
    );
    assert_eq!(host.echoed[0].1, Echo::LOG);
    assert_eq!(host.echoed[2].1, Echo::BOTH);
}

#[test]
fn log_command_goes_to_host() {
    let host = run_ok("log log.run\nlog log.more append\nlog none\n");
    assert_eq!(
        host.logs,
        [
            (Some("log.run".to_string()), false),
            (Some("log.more".to_string()), true),
            (None, false)
        ]
    );
}

#[test]
fn quit_stops_everything() {
    let (host, result) = run("cmd a\nif \"1\" then \"quit\" \"cmd b\"\ncmd c\n");
    assert_eq!(result.unwrap(), Finish::Quit);
    assert_eq!(host.commands, ["cmd a"]);
}

#[test]
fn command_limit_stops_an_endless_jump_loop() {
    let mut interpreter = Interpreter::new();
    interpreter.set_command_limit(Some(100));
    let mut host = Recorder::default();
    let error = interpreter
        .run_str("in.loop", "label l\ncmd\njump SELF l\n", &mut host)
        .unwrap_err();
    assert!(
        error.to_string().contains("command limit of 100 reached"),
        "{error}"
    );
    assert_eq!(interpreter.commands_executed(), 101);
}

#[test]
fn self_running_if_hits_the_depth_limit() {
    // The string holds an `if` that runs the same string again.
    let deck = "variable s string \"if 1 then '$s'\"\nif \"1\" then \"$s\"\n";
    let error = run_err(deck);
    assert!(error.contains("if commands nested deeper than"), "{error}");
}

#[test]
fn state_persists_between_runs() {
    let mut interpreter = Interpreter::new();
    let mut host = Recorder::default();
    interpreter
        .run_str("a", "variable x index 1\n", &mut host)
        .unwrap();
    interpreter.run_str("b", "cmd $x\n", &mut host).unwrap();
    interpreter
        .execute("cmd ${x}2", Location::new("lib", 1), &mut host)
        .unwrap();
    assert_eq!(host.commands, ["cmd 1", "cmd 12"]);
}

#[test]
fn garbage_input_never_panics() {
    // A deterministic stream of nasty lines: quotes, dollars, brackets, control words.
    let pieces = [
        "\"", "'", "$", "${", "}", "$(", ")", "(", "&", "#", "if", "then", "elif", "else", "jump",
        "SELF", "label", "next", "variable", "equal", "loop", "index", "string", "print", "x", "1",
        "v_x", "^", "/", "0", "\n", " ", "include", "echo", "quit", "[", "]", "c_", "!", "==",
    ];
    let mut seed: u64 = 0x9e37_79b9_7f4a_7c15;
    for _ in 0..300 {
        let mut deck = String::new();
        for _ in 0..60 {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            deck.push_str(pieces[(seed % pieces.len() as u64) as usize]);
            if seed % 3 == 0 {
                deck.push(' ');
            }
        }
        let mut interpreter = Interpreter::new();
        interpreter.set_command_limit(Some(1000));
        let mut host = Recorder::default();
        let _ = interpreter.run_str("in.fuzz", &deck, &mut host);
    }
}

#[test]
fn next_with_several_variables_ends_when_the_shortest_is_exhausted() {
    let deck = "\
variable a index 1 2 3
variable b index x y
label top
body $a $b
next a b
jump SELF top
after $a
";
    assert_eq!(run_ok(deck).commands, ["body 1 x", "body 2 y", "after 3"]);
}

#[test]
fn apostrophe_in_print_text_stops_substitution_as_in_liggghts() {
    // print substitutes its text with the same quote rules, and the apostrophe opens a quote.
    let host = run_ok("variable a index 7\nprint \"it's $a\"\nprint \"a is $a\"\n");
    assert_eq!(host.printed, "it's $a\na is 7\n");
}

#[test]
fn command_keeps_raw_text_and_location() {
    let host = run_ok("variable a index 7\n\ncmd $a &\n  more # note\n");
    let mut interpreter = Interpreter::new();
    let mut host2 = Recorder::default();
    interpreter
        .run_str("in.raw", "cmd $(1+1) 'q q' # c\n", &mut host2)
        .unwrap();
    assert_eq!(host.commands, ["cmd 7 more"]);
    assert_eq!(host.locations[0], Location::new("in.test", 3));
    assert_eq!(host.texts[0], "cmd $a   more # note");
    assert_eq!(host2.commands, ["cmd 2 q q"]);
    assert_eq!(host2.texts[0], "cmd $(1+1) 'q q' # c");
}
