//! The command examples of the documentation run as shown, so that they cannot drift.
//!
//! Every line of a ` ```sh ` block of README.md and docs/*.md that starts with `ductus ` (a
//! pipeline of them included, `\` continuing a line) runs through `sh` in document order, one
//! scratch folder per file, where `tests/` and `glyphs/` are the repository's and `letter.txt`
//! is a page of text; it must succeed. A ` ```console ` block shows `$ COMMAND` lines each
//! followed by what the command prints on standard output, which must be that exactly (CRLF
//! line ends read as LF).

use std::path::Path;
use std::process::Command;

use crate::{ductus, repo, scratch};

/// One example: a command, and the output shown for it (console blocks only).
#[derive(Debug)]
struct Example {
    line: usize,
    command: String,
    shown: Option<String>,
}

/// The examples of a Markdown file.
fn examples(markdown: &str) -> Vec<Example> {
    let mut out = Vec::new();
    let mut block: Option<&str> = None;
    let mut pending = String::new();
    let mut start = 0;
    for (i, line) in markdown.lines().enumerate() {
        if let Some(tag) = line.strip_prefix("```") {
            block = match block {
                None => Some(tag.trim()),
                Some(_) => None,
            };
            continue;
        }
        match block {
            Some("sh") => {
                if pending.is_empty() {
                    start = i + 1;
                }
                let code = strip_comment(line);
                match code.strip_suffix('\\') {
                    Some(part) => pending.push_str(part),
                    None => {
                        pending.push_str(code);
                        let command = std::mem::take(&mut pending);
                        if command.trim_start().starts_with("ductus ") {
                            out.push(Example {
                                line: start,
                                command: command.trim().to_owned(),
                                shown: None,
                            });
                        }
                    }
                }
            }
            Some("console") => {
                if let Some(command) = line.strip_prefix("$ ") {
                    out.push(Example {
                        line: i + 1,
                        command: command.trim().to_owned(),
                        shown: Some(String::new()),
                    });
                } else if let Some(Example {
                    shown: Some(shown), ..
                }) = out.last_mut()
                {
                    shown.push_str(line);
                    shown.push('\n');
                }
            }
            _ => {}
        }
    }
    out
}

/// `line` without a trailing `# comment` (a `#` after white space, outside quotes).
fn strip_comment(line: &str) -> &str {
    let mut quote: Option<char> = None;
    let mut previous = ' ';
    for (i, c) in line.char_indices() {
        match quote {
            Some(q) if c == q => quote = None,
            Some(_) => {}
            None if c == '"' || c == '\'' => quote = Some(c),
            None if c == '#' && previous.is_whitespace() => return line[..i].trim_end(),
            None => {}
        }
        previous = c;
    }
    line.trim_end()
}

/// Runs every example of the file `name` (relative to the repository): how many, and the
/// failures.
fn run_file(name: &str, bin_dir: &Path) -> (usize, Vec<String>) {
    let text = std::fs::read_to_string(repo().join(name)).expect("read the documentation");
    let dir = scratch(&format!("docs-{}", name.replace(['/', '.'], "-")));
    for link in ["tests", "glyphs"] {
        std::os::unix::fs::symlink(repo().join(link), dir.join(link)).expect("link the repository");
    }
    std::fs::write(
        dir.join("letter.txt"),
        "Dear Ada,\n\nthank you for the letter. The garden is full of roses this year, and the \
         evenings are long and warm.\n\nYours, Charles\n",
    )
    .expect("write letter.txt");
    let path = format!(
        "{}:{}",
        bin_dir.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let mut failures = Vec::new();
    let found = examples(&text);
    for example in &found {
        if example.command.starts_with("ductus edit ") {
            if let Err(e) = serves(&example.command, &dir, &path) {
                failures.push(format!(
                    "{name}:{}: `{}`: {e}",
                    example.line, example.command
                ));
            }
            continue;
        }
        let out = Command::new("sh")
            .arg("-c")
            .arg(&example.command)
            .current_dir(&dir)
            .env("PATH", &path)
            .output()
            .expect("run sh");
        let at = format!("{name}:{}: `{}`", example.line, example.command);
        if !out.status.success() {
            failures.push(format!(
                "{at} failed: {}",
                String::from_utf8_lossy(&out.stderr).trim()
            ));
            continue;
        }
        if let Some(shown) = &example.shown {
            // CSV ends its lines with CRLF (RFC 4180); Markdown shows them as lines.
            let printed = String::from_utf8_lossy(&out.stdout).replace("\r\n", "\n");
            if printed != *shown {
                failures.push(format!(
                    "{at} prints\n{printed}where the documentation shows\n{shown}"
                ));
            }
        }
    }
    (found.len(), failures)
}

/// A documented `ductus edit` serves until Ctrl-C: it must print its address within a minute (a
/// font is fitted first), and stop cleanly on SIGINT.
fn serves(command: &str, dir: &Path, path: &str) -> Result<(), String> {
    use std::io::BufRead;
    let mut child = Command::new("sh")
        .arg("-c")
        .arg(format!("exec {command}"))
        .current_dir(dir)
        .env("PATH", path)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .map_err(|e| e.to_string())?;
    let stdout = child.stdout.take().ok_or("no standard output")?;
    let (send, receive) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let mut line = String::new();
        let _ = std::io::BufReader::new(stdout).read_line(&mut line);
        let _ = send.send(line);
    });
    let line = receive.recv_timeout(std::time::Duration::from_secs(60));
    let pid = child.id().to_string();
    let _ = Command::new("kill").args(["-INT", &pid]).status();
    let status = child.wait().map_err(|e| e.to_string())?;
    let line = line.map_err(|_| "printed no address within 60 s".to_owned())?;
    if !line.contains("http://127.0.0.1:") {
        let mut err = String::new();
        if let Some(mut e) = child.stderr.take() {
            let _ = std::io::Read::read_to_string(&mut e, &mut err);
        }
        return Err(format!("printed {line:?}, not its address: {}", err.trim()));
    }
    if !status.success() {
        return Err(format!("exited with {status} on SIGINT"));
    }
    Ok(())
}

/// Every `ductus` command shown in the README and in docs/ runs, and prints what is shown.
#[test]
fn the_documented_commands_run_as_shown() {
    let binary = ductus().get_program().to_owned();
    let bin_dir = Path::new(&binary).parent().expect("the binary's folder");
    let mut files = vec!["README.md".to_owned()];
    let mut docs: Vec<String> = std::fs::read_dir(repo().join("docs"))
        .expect("docs/")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".md"))
        .map(|n| format!("docs/{n}"))
        .collect();
    docs.sort();
    files.extend(docs);
    let mut failures = Vec::new();
    let mut commands = 0;
    for file in &files {
        let (count, failed) = run_file(file, bin_dir);
        commands += count;
        failures.extend(failed);
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
    // The README and docs/cli.md alone show about 40.
    assert!(commands >= 40, "only {commands} documented commands found");
}

#[test]
fn examples_are_read_from_sh_and_console_blocks() {
    let md = "text\n```sh\nductus write \"a # b\" -o a.svg   # a comment\nls\nductus plan x \\\n    -o y\n```\n\
              ```console\n$ ductus glyphs\nscripts\nreadability\n```\n```text\nductus bench\n```\n";
    let found = examples(md);
    let commands: Vec<&str> = found.iter().map(|e| e.command.as_str()).collect();
    assert_eq!(
        commands,
        [
            "ductus write \"a # b\" -o a.svg",
            "ductus plan x     -o y",
            "ductus glyphs"
        ]
    );
    assert_eq!(found[2].shown.as_deref(), Some("scripts\nreadability\n"));
    assert_eq!(found[0].line, 3);
}
