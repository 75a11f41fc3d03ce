#!/usr/bin/env python3
"""Every reference to a document resolves inside the repository.

Usage: check_refs.py ROOT               check the tree under ROOT (exit 1 on any dead reference)
       check_refs.py --self-test DIR    check the checker on the fixtures in DIR (good/, broken/)

What counts as a reference, in every scanned file (code, headers, scripts, CMake, docs):
- a path ending in `.md` (`docs/method.md`, `tests/fuzz/README.md`), optionally with an
  `#anchor`; and in Markdown files, the target of every relative link or image `[..](target)`.
  In a Markdown file a path is relative to the file's directory (as a link is) or, failing
  that, to ROOT; one starting with `./` or `../` only to the file's directory. In any other
  file a path is relative to ROOT or, failing that, to the file's directory. A path that leaves
  ROOT (absolute, or with `..` going above it) is an error even if the file exists;
- a section sign followed by a number, `§N` or `§N.M`. It belongs to the `.md` path before it
  on the same line when only other sections, commas, `and`/`or` and spaces stand between them
  (`docs/method.md §N, §M and §N.M`; also after a link's closing parenthesis). A bare one in a
  Markdown file means that file; a bare one anywhere else is an error: say which document.

How `§N` maps to a heading: `§N` is the heading `## N. Title` (or any deeper level; the dot
after the number is optional), `§N.M` the heading `### N.M Title`. A document's section numbers
must be unique. A `#` line inside a fenced code block is not a heading; references there are
checked like any other. An `#anchor` must be the GitHub anchor of one of the target's headings.

Not scanned: build trees (build*), hidden directories other than .ci, out/, the fuzz corpus,
files that are neither text sources (by suffix) nor scripts (#!), and this checker's own
fixtures (tests/docs/fixtures), which hold dead references on purpose.
"""
import os
import re
import sys

TEXT_SUFFIXES = {".md", ".cpp", ".hpp", ".h", ".in", ".cmake", ".txt", ".py", ".mjs", ".js", ".sh"}
EXCLUDED = {"tests/docs/fixtures", "tests/fuzz/corpus", "out"}

MD_PATH = re.compile(r"(?<![\w./-])((?:\.{1,2}/)*/?(?:[\w+-][\w.+-]*/)*[\w+-][\w.+-]*\.md)(#[\w-]+)?(?!\w)")
SECTION = re.compile(r"§\s?(\d+(?:\.\d+)*)")
LINK = re.compile(r"\]\(([^)\s]+)\)")
HEADING = re.compile(r"^(#{1,6})\s+(.*?)\s*#*\s*$")
NUMBERED = re.compile(r"^(\d+(?:\.\d+)*)\.?\s+\S")
FENCE = re.compile(r"^\s*(```|~~~)")
CHAIN_FILLER = re.compile(r"^\)?(?:[\s,;&]|and\b|or\b)*$")
SCHEME = re.compile(r"^[a-z][a-z0-9+.-]*:")


def rel(root, path):
    return os.path.relpath(path, root).replace(os.sep, "/")


def starts_with_shebang(path):
    with open(path, "rb") as f:
        return f.read(2) == b"#!"


def scanned_files(root):
    for directory, dirs, files in os.walk(root):
        here = rel(root, directory)
        keep = []
        for d in sorted(dirs):
            sub = d if here == "." else f"{here}/{d}"
            if d.startswith("build") or (d.startswith(".") and d != ".ci") or sub in EXCLUDED:
                continue
            keep.append(d)
        dirs[:] = keep
        for f in sorted(files):
            path = os.path.join(directory, f)
            suffix = os.path.splitext(f)[1]
            if suffix in TEXT_SUFFIXES or (suffix == "" and starts_with_shebang(path)):
                yield path


def github_anchor(title):
    return re.sub(r"[^\w\- ]", "", title.strip().lower()).replace(" ", "-")


class Document:
    """The numbered sections and the anchors of one Markdown file."""

    def __init__(self, path):
        self.sections = {}    # "5.1" -> line
        self.duplicates = []  # (number, line)
        self.anchors = set()
        fenced = False
        seen = {}
        with open(path, encoding="utf-8") as f:
            for line_number, line in enumerate(f, 1):
                if FENCE.match(line):
                    fenced = not fenced
                    continue
                m = None if fenced else HEADING.match(line)
                if not m:
                    continue
                title = m.group(2)
                anchor = github_anchor(title.replace("`", ""))
                count = seen.get(anchor, 0)
                seen[anchor] = count + 1
                self.anchors.add(anchor if count == 0 else f"{anchor}-{count}")
                n = NUMBERED.match(title)
                if n and len(m.group(1)) >= 2:
                    if n.group(1) in self.sections:
                        self.duplicates.append((n.group(1), line_number))
                    else:
                        self.sections[n.group(1)] = line_number


class Checker:
    def __init__(self, root):
        self.root = os.path.realpath(root)
        self.documents = {}
        self.errors = []  # (file, line, kind, message)

    def document(self, path):
        if path not in self.documents:
            self.documents[path] = Document(path)
        return self.documents[path]

    def error(self, path, line, kind, message):
        self.errors.append((rel(self.root, path), line, kind, message))

    def resolve(self, citing, target):
        """(the file `target` names from `citing`, None), or (None, what is wrong)."""
        if target.startswith("/"):
            return None, "leaves-repo"
        here = os.path.dirname(citing)
        if not citing.endswith(".md"):
            bases = [self.root, here]
        elif target.startswith(("./", "../")):
            bases = [here]
        else:
            bases = [here, self.root]
        for base in bases:
            candidate = os.path.realpath(os.path.join(base, target))
            if os.path.commonpath([candidate, self.root]) != self.root:
                return None, "leaves-repo"
            if os.path.exists(candidate):
                return candidate, None
        return None, "missing-file"

    def check_target(self, citing, line, target, anchor, sections):
        path, problem = self.resolve(citing, target)
        if problem == "leaves-repo":
            return self.error(citing, line, problem, f"{target} is outside the repository")
        if problem == "missing-file":
            return self.error(citing, line, problem, f"{target} does not exist")
        if not path.endswith(".md"):
            return
        doc = self.document(path)
        if anchor and anchor not in doc.anchors:
            self.error(citing, line, "missing-anchor", f"{target} has no heading with anchor #{anchor}")
        for s in sections:
            if s not in doc.sections:
                self.error(citing, line, "missing-section", f"{target} has no section §{s} (heading '## {s}. ...')")

    def check_file(self, path):
        markdown = path.endswith(".md")
        try:
            with open(path, encoding="utf-8") as f:
                lines = f.readlines()
        except UnicodeDecodeError:
            return  # not text
        if markdown:
            for number, line in self.document(path).duplicates:
                self.error(path, line, "duplicate-section", f"section §{number} is numbered twice")
        for line_number, text in enumerate(lines, 1):
            paths = [(m.start(1), m.end(1), m.group(1), (m.group(2) or "#")[1:]) for m in MD_PATH.finditer(text)]
            cited = [[] for _ in paths]
            for m in SECTION.finditer(text):
                owner = None
                for i, (_, end, _, _) in enumerate(paths):
                    if end <= m.start() and CHAIN_FILLER.match(SECTION.sub("", text[end:m.start()])):
                        owner = i
                if owner is not None:
                    cited[owner].append(m.group(1))
                elif not markdown:
                    self.error(path, line_number, "bare-section",
                               f"§{m.group(1)} names no document: write docs/<file>.md §{m.group(1)}")
                elif m.group(1) not in self.document(path).sections:
                    self.error(path, line_number, "missing-section", f"this document has no section §{m.group(1)}")
            link_targets = set()
            if markdown:
                for m in LINK.finditer(text):
                    if SCHEME.match(m.group(1)):
                        continue  # https:, mailto:
                    target, _, anchor = m.group(1).partition("#")
                    if target:
                        link_targets.add(m.start(1))
                        self.check_target(path, line_number, target, anchor, [])
                    elif anchor not in self.document(path).anchors:
                        self.error(path, line_number, "missing-anchor", f"this document has no heading #{anchor}")
            for (start, _, target, anchor), sections in zip(paths, cited):
                if start in link_targets and not sections:
                    continue  # checked as a link
                self.check_target(path, line_number, target, anchor, sections)

    def run(self):
        for path in scanned_files(self.root):
            self.check_file(path)
        return self.errors


def check(root):
    errors = Checker(root).run()
    for file, line, kind, message in errors:
        print(f"{file}:{line}: {kind}: {message}")
    print(f"check_refs: {len(errors)} dead reference(s) under {root}")
    return 1 if errors else 0


EXPECT = re.compile(r"expect:\s*([a-z-]+)")


def self_test(fixtures):
    """good/ must give no error; in broken/ each line marked `expect: KIND` exactly that one."""
    failures = []
    good = Checker(os.path.join(fixtures, "good")).run()
    failures += [f"good/{f}:{line}: unexpected {kind}: {message}" for f, line, kind, message in good]
    broken = os.path.realpath(os.path.join(fixtures, "broken"))
    found = {(f, line, kind) for f, line, kind, _ in Checker(broken).run()}
    expected = set()
    for path in scanned_files(broken):
        with open(path, encoding="utf-8") as f:
            for line_number, line in enumerate(f, 1):
                expected |= {(rel(broken, path), line_number, m.group(1)) for m in EXPECT.finditer(line)}
    failures += [f"broken/{f}:{line}: {kind} not reported" for f, line, kind in sorted(expected - found)]
    failures += [f"broken/{f}:{line}: {kind} reported, not expected" for f, line, kind in sorted(found - expected)]
    for failure in failures:
        print(failure)
    kinds = sorted({kind for _, _, kind in expected})
    print(f"check_refs self-test: good/ {len(good)} error(s); broken/ {len(found & expected)} of "
          f"{len(expected)} expected errors reported ({', '.join(kinds)}); {len(failures)} failure(s)")
    return 1 if failures or not expected else 0


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--self-test":
        sys.exit(self_test(sys.argv[2]))
    if len(sys.argv) == 2:
        sys.exit(check(sys.argv[1]))
    print(__doc__, file=sys.stderr)
    sys.exit(2)
