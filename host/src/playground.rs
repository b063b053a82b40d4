//! `cardray playground`: builds the page's WebAssembly module and serves the page
//! (`examples/web/`) on 127.0.0.1, with the example minray scenes beside it.
//!
//! The page is plain files (HTML, a module script, a Web Worker, CSS) and the module is
//! `cargo build --release --target wasm32-unknown-unknown -p cardray-web`, so the server
//! only maps a few paths to files, with the right MIME types (browsers compile a module
//! streamed only when it comes as `application/wasm`). `examples/web/README.md` says how
//! the page works.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

use clap::Args;

use crate::scene_file;

/// `cardray playground [--port N] [--no-build]`.
#[derive(Debug, Args)]
pub struct PlaygroundArgs {
    /// The port to serve on, on 127.0.0.1; 0 takes any free port (the printed address says
    /// which).
    #[arg(long, default_value_t = 8000)]
    pub port: u16,
    /// Serve the module as it was last built, without running `cargo build` first.
    #[arg(long)]
    pub no_build: bool,
}

/// The package of the page's module, and its file.
const PACKAGE: &str = "cardray-web";
const WASM_TARGET: &str = "wasm32-unknown-unknown";
const WASM_FILE: &str = "cardray_web.wasm";

/// What the server serves: the page's folder, the example scenes and the module.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Site {
    /// The page: `examples/web/`.
    pub web: PathBuf,
    /// The example scenes: `examples/scenes/` (the minray ones are offered).
    pub scenes: PathBuf,
    /// The module, `cardray_web.wasm` in cargo's target folder.
    pub wasm: PathBuf,
}

impl Site {
    /// The repository's page and scenes, and the module where `cargo build` puts it
    /// (`$CARGO_TARGET_DIR`, else the repository's `target/`).
    pub fn of_repository(root: &Path) -> Self {
        let target = std::env::var_os("CARGO_TARGET_DIR")
            .map(PathBuf::from)
            .map_or_else(|| root.join("target"), |t| root.join(t));
        Self {
            web: root.join("examples/web"),
            scenes: root.join("examples/scenes"),
            wasm: target.join(WASM_TARGET).join("release").join(WASM_FILE),
        }
    }

    /// The example scenes the minray reader accepts (`.h` headers and minray TOML), by
    /// name, sorted: the page's list.
    pub fn minray_scenes(&self) -> Vec<String> {
        let Ok(entries) = std::fs::read_dir(&self.scenes) else {
            return Vec::new();
        };
        let mut names: Vec<String> = entries
            .filter_map(|e| e.ok())
            .filter_map(|e| e.file_name().into_string().ok())
            .filter(|name| plain_name(name) && scene_file::load(&self.scenes.join(name)).is_ok())
            .collect();
        names.sort();
        names
    }

    /// The file and MIME type for a request's path (its query left off), or `None`.
    pub fn resolve(&self, url: &str) -> Option<(PathBuf, &'static str)> {
        let path = url.split(['?', '#']).next().unwrap_or("");
        let relative = path.strip_prefix('/')?;
        if relative
            .split('/')
            .any(|part| !plain_name(part) && !part.is_empty())
        {
            return None;
        }
        let (file, mime) = match relative {
            "" => (
                self.web.join("index.html"),
                mime_type(Path::new("index.html"))?,
            ),
            WASM_FILE => (self.wasm.clone(), "application/wasm"),
            _ => match relative.strip_prefix("scenes/") {
                Some(name) if self.minray_scenes().iter().any(|n| n == name) => {
                    (self.scenes.join(name), "text/plain; charset=utf-8")
                }
                Some(_) => return None,
                // The page's own files (not the module's source in wasm/).
                None if relative.starts_with("wasm/") => return None,
                None => {
                    let file = self.web.join(relative);
                    let mime = mime_type(&file)?;
                    (file, mime)
                }
            },
        };
        file.is_file().then_some((file, mime))
    }

    /// The list of scenes as JSON (`["minray.h", "minray.toml"]`).
    fn scenes_json(&self) -> String {
        let names: Vec<String> = self
            .minray_scenes()
            .iter()
            .map(|n| format!("\"{n}\""))
            .collect();
        format!("[{}]", names.join(", "))
    }

    /// Answers requests until the server fails.
    pub fn serve(&self, server: &tiny_http::Server) {
        for request in server.incoming_requests() {
            let response = self.answer(request.method(), request.url());
            // A client that went away is no reason to stop.
            let _ = request.respond(response);
        }
    }

    fn answer(
        &self,
        method: &tiny_http::Method,
        url: &str,
    ) -> tiny_http::Response<std::io::Cursor<Vec<u8>>> {
        if !matches!(method, tiny_http::Method::Get | tiny_http::Method::Head) {
            return text(405, "only GET and HEAD\n");
        }
        if url.split('?').next() == Some("/scenes.json") {
            return with_type(
                tiny_http::Response::from_data(self.scenes_json().into_bytes()),
                "application/json",
            );
        }
        let Some((file, mime)) = self.resolve(url) else {
            return text(404, "not found\n");
        };
        match std::fs::read(&file) {
            Ok(bytes) => with_type(tiny_http::Response::from_data(bytes), mime),
            Err(e) => text(500, &format!("{}: {e}\n", file.display())),
        }
    }
}

/// A name of letters, digits, `.`, `_` and `-`, not starting with a dot (no `..`, no hidden
/// files).
fn plain_name(name: &str) -> bool {
    !name.is_empty()
        && !name.starts_with('.')
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-'))
}

/// The MIME type of the files the page is made of, by extension; `None` for any other
/// (the scenes are served as text, the module as `application/wasm`).
pub fn mime_type(path: &Path) -> Option<&'static str> {
    let extension = path.extension()?.to_str()?;
    Some(match extension {
        "html" => "text/html; charset=utf-8",
        "js" => "text/javascript; charset=utf-8",
        "css" => "text/css; charset=utf-8",
        "wasm" => "application/wasm",
        "png" => "image/png",
        "svg" => "image/svg+xml",
        _ => return None,
    })
}

fn with_type<R: std::io::Read>(
    response: tiny_http::Response<R>,
    mime: &str,
) -> tiny_http::Response<R> {
    // Every file is read afresh: a rebuilt module or an edited page shows on reload.
    let headers = [("Content-Type", mime), ("Cache-Control", "no-store")];
    headers.into_iter().fold(
        response,
        |r, (name, value)| match tiny_http::Header::from_bytes(name.as_bytes(), value.as_bytes()) {
            Ok(header) => r.with_header(header),
            Err(()) => r,
        },
    )
}

fn text(status: u16, body: &str) -> tiny_http::Response<std::io::Cursor<Vec<u8>>> {
    with_type(
        tiny_http::Response::from_data(body.as_bytes().to_vec()).with_status_code(status),
        "text/plain; charset=utf-8",
    )
}

/// The repository this command was built from (the page and scenes live there).
fn repository() -> Result<PathBuf, String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default();
    if root.join("examples/web/index.html").is_file() {
        Ok(root)
    } else {
        Err(format!(
            "the playground's page is not at {}: run `cargo run --release -- playground` \
             in cardray's repository",
            root.join("examples/web").display()
        ))
    }
}

/// Builds the module: `$CARGO build --release --target wasm32-unknown-unknown -p
/// cardray-web` in the repository.
fn build(root: &Path) -> Result<(), String> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let args = ["build", "--release", "--target", WASM_TARGET, "-p", PACKAGE];
    eprintln!(
        "cardray: building the page's module: cargo {}",
        args.join(" ")
    );
    let status = Command::new(&cargo)
        .args(args)
        .current_dir(root)
        .status()
        .map_err(|e| format!("cannot run {}: {e}", cargo.to_string_lossy()))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!(
            "building the page's module failed ({status}); the target may be missing: \
             rustup target add {WASM_TARGET}"
        ))
    }
}

/// `cardray playground`: builds the module (unless `--no-build`), prints the address and
/// serves until interrupted.
pub fn run(args: &PlaygroundArgs) -> Result<(), String> {
    let root = repository()?;
    if !args.no_build {
        build(&root)?;
    }
    let site = Site::of_repository(&root);
    if !site.wasm.is_file() {
        return Err(format!(
            "{}: no module; build it with `cargo build --release --target {WASM_TARGET} -p \
             {PACKAGE}`, or run without --no-build",
            site.wasm.display()
        ));
    }
    let server = tiny_http::Server::http(("127.0.0.1", args.port))
        .map_err(|e| format!("cannot listen on 127.0.0.1:{}: {e}", args.port))?;
    let port = server.server_addr().to_ip().map_or(args.port, |a| a.port());
    println!("cardray: playground at http://127.0.0.1:{port}/ (Ctrl-C stops it)");
    // The address must reach a script reading a pipe before the first request.
    std::io::stdout().flush().map_err(|e| e.to_string())?;
    site.serve(&server);
    Err("the server stopped".to_owned())
}

#[cfg(test)]
mod tests {
    use std::io::{Read, Write};
    use std::net::TcpStream;

    use super::*;

    fn site() -> (tempfile::TempDir, Site) {
        let dir = tempfile::tempdir().unwrap();
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let wasm = dir.path().join(WASM_FILE);
        std::fs::write(&wasm, b"\0asm\x01\0\0\0").unwrap();
        let site = Site {
            wasm,
            ..Site::of_repository(&root)
        };
        (dir, site)
    }

    #[test]
    fn the_scenes_offered_are_the_minray_ones() {
        let (_dir, site) = site();
        let scenes = site.minray_scenes();
        assert!(scenes.contains(&"minray.h".to_owned()), "{scenes:?}");
        assert!(scenes.contains(&"minray.toml".to_owned()), "{scenes:?}");
        assert!(
            !scenes.iter().any(|s| s == "cornell.toml"),
            "lecture scenes are not"
        );
    }

    #[test]
    fn paths_map_to_the_page_the_scenes_and_the_module_only() {
        let (_dir, site) = site();
        let (file, mime) = site.resolve("/").unwrap();
        assert_eq!(
            (file, mime),
            (site.web.join("index.html"), "text/html; charset=utf-8")
        );
        assert_eq!(
            site.resolve("/cardray_web.wasm?v=2").unwrap().1,
            "application/wasm"
        );
        assert_eq!(
            site.resolve("/worker.js").unwrap().1,
            "text/javascript; charset=utf-8"
        );
        assert_eq!(
            site.resolve("/scenes/minray.h").unwrap().0,
            site.scenes.join("minray.h")
        );
        for refused in [
            "/scenes/cornell.toml",
            "/../Cargo.toml",
            "/wasm/../../../Cargo.toml",
            "/wasm/Cargo.toml",
            "/.hidden.js",
            "/missing.js",
            "scenes/minray.h",
        ] {
            assert_eq!(site.resolve(refused), None, "{refused}");
        }
    }

    /// One request over TCP: the status line, the headers and the body.
    fn get(port: u16, method: &str, path: &str) -> (String, Vec<u8>) {
        let mut stream = TcpStream::connect(("127.0.0.1", port)).unwrap();
        write!(
            stream,
            "{method} {path} HTTP/1.0\r\nHost: localhost\r\n\r\n"
        )
        .unwrap();
        let mut reply = Vec::new();
        stream.read_to_end(&mut reply).unwrap();
        let split = reply.windows(4).position(|w| w == b"\r\n\r\n").unwrap();
        let head = String::from_utf8(reply[..split].to_vec()).unwrap();
        (head, reply[split + 4..].to_vec())
    }

    #[test]
    fn the_server_answers_with_the_files_and_their_types() {
        let (_dir, site) = site();
        let server = tiny_http::Server::http("127.0.0.1:0").unwrap();
        let port = server.server_addr().to_ip().unwrap().port();
        let serving = site.clone();
        std::thread::spawn(move || serving.serve(&server));
        let (head, body) = get(port, "GET", "/cardray_web.wasm");
        assert!(
            head.starts_with("HTTP/1.1 200") || head.starts_with("HTTP/1.0 200"),
            "{head}"
        );
        assert!(head.contains("Content-Type: application/wasm"), "{head}");
        assert_eq!(body, b"\0asm\x01\0\0\0");
        let (head, body) = get(port, "GET", "/scenes.json");
        assert!(head.contains("Content-Type: application/json"), "{head}");
        let list = String::from_utf8(body).unwrap();
        assert!(
            list.starts_with('[') && list.contains("\"minray.h\""),
            "{list}"
        );
        let (head, body) = get(port, "GET", "/scenes/minray.h");
        assert!(head.contains("Content-Type: text/plain"), "{head}");
        assert_eq!(body, std::fs::read(site.scenes.join("minray.h")).unwrap());
        assert!(get(port, "GET", "/nothing.html").0.contains(" 404 "));
        assert!(get(port, "POST", "/").0.contains(" 405 "));
    }
}
