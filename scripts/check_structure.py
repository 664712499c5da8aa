#!/usr/bin/env python3
"""Structure checks of the Rust sources (run by scripts/test.sh).

* no file in crates/*/src over 800 lines (test files aside: `tests.rs`, `tests/`);
* no function over 100 lines (test modules aside; a function whose body is mostly a
  table may carry `// structure: table` on the line before its `fn`);
* no cycle between the top-level modules of a crate (read from the `crate::` paths).

Prints one line per problem and exits 1 when there is any.
"""
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FILE_MAX = 800
FN_MAX = 100
FN_RE = re.compile(r"^\s*(pub(\([^)]*\))?\s+)?(const\s+)?(async\s+)?(unsafe\s+)?(extern\s+\"[^\"]*\"\s+)?fn\s+(\w+)")


def is_test_file(p: Path) -> bool:
    return p.name == "tests.rs" or "tests" in p.parts[p.parts.index("src") + 1:-1] or p.name.endswith("_tests.rs")


def strip_code(line: str) -> str:
    """The line without string literals, char literals and // comments (close enough for braces)."""
    line = re.sub(r'"(\\.|[^"\\])*"', '""', line)
    line = re.sub(r"'(\\.|[^'\\])'", "''", line)
    i = line.find("//")
    return line if i < 0 else line[:i]


def long_functions(path: Path):
    lines = path.read_text().splitlines()
    out = []
    in_test_mod = None  # brace depth at which a #[cfg(test)] module started
    depth = 0
    pending_test = False
    i = 0
    while i < len(lines):
        raw = lines[i]
        code = strip_code(raw)
        if "#[cfg(test)]" in code:
            pending_test = True
        m = FN_RE.match(code)
        if m and in_test_mod is None and "{" in "".join(strip_code(l) for l in lines[i:i + 12]):
            table = i > 0 and "structure: table" in lines[i - 1]
            # find the body's extent
            d = 0
            started = False
            j = i
            while j < len(lines):
                c = strip_code(lines[j])
                if not started and ";" in c and "{" not in c and d == 0:
                    break  # a declaration without body
                for ch in c:
                    if ch == "{":
                        d += 1
                        started = True
                    elif ch == "}":
                        d -= 1
                if started and d == 0:
                    break
                j += 1
            n = j - i + 1
            if started and n > FN_MAX and not table:
                out.append((i + 1, m.group(7), n))
        if pending_test and re.match(r"^\s*(pub\s+)?mod\s+\w+\s*\{", code) and in_test_mod is None:
            in_test_mod = depth
            pending_test = False
        elif pending_test and re.match(r"^\s*(pub\s+)?(mod|fn|use|impl)\b", code):
            pending_test = False
        for ch in code:
            if ch == "{":
                depth += 1
            elif ch == "}":
                depth -= 1
                if in_test_mod is not None and depth == in_test_mod:
                    in_test_mod = None
        i += 1
    return out


def module_of(src: Path, p: Path) -> str:
    rel = p.relative_to(src).parts
    return rel[0][:-3] if len(rel) == 1 else rel[0]


def cycles(src: Path):
    edges = {}
    for p in src.rglob("*.rs"):
        if is_test_file(p):
            continue
        m = module_of(src, p)
        text = "\n".join(strip_code(l) for l in p.read_text().splitlines())
        # drop #[cfg(test)] modules roughly: everything after the first `#[cfg(test)]\nmod`
        cut = re.search(r"#\[cfg\(test\)\]\s*mod\s+\w+\s*\{", text)
        if cut:
            text = text[:cut.start()]
        for t in set(re.findall(r"crate::(\w+)", text)):
            if t != m and (src / f"{t}.rs").exists() or (src / t).is_dir():
                if t != m:
                    edges.setdefault(m, set()).add(t)
        for t in set(re.findall(r"use crate::\{([^}]*)\}", text)):
            for name in re.findall(r"(\w+)", t):
                if name != m and ((src / f"{name}.rs").exists() or (src / name).is_dir()):
                    edges.setdefault(m, set()).add(name)
    found = []
    state = {}

    def dfs(u, stack):
        state[u] = 1
        stack.append(u)
        for v in sorted(edges.get(u, ())):
            if state.get(v) == 1:
                found.append(stack[stack.index(v):] + [v])
            elif v not in state:
                dfs(v, stack)
        stack.pop()
        state[u] = 2

    for u in sorted(edges):
        if u not in state:
            dfs(u, [])
    return found


def main() -> int:
    problems = []
    for src in sorted(ROOT.glob("crates/*/src")):
        for p in sorted(src.rglob("*.rs")):
            if is_test_file(p):
                continue
            n = len(p.read_text().splitlines())
            if n > FILE_MAX:
                problems.append(f"{p.relative_to(ROOT)}: {n} lines (at most {FILE_MAX})")
            for line, name, length in long_functions(p):
                problems.append(f"{p.relative_to(ROOT)}:{line}: fn {name} is {length} lines (at most {FN_MAX})")
        for cyc in cycles(src):
            problems.append(f"{src.relative_to(ROOT)}: module cycle {' -> '.join(cyc)}")
    for p in problems:
        print(p)
    if problems:
        print(f"{len(problems)} structure problem(s)")
        return 1
    print("structure: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
