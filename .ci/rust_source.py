"""Reading Rust source the way the .ci checks need it, shared by module-cycles and code-length.

`split_tests(text)` returns the code and the child modules declared `#[cfg(test)] mod name;`.
The code is the text with the same length and the same lines, so offsets and
line numbers still point into the file, but with comments of every kind blanked to spaces,
the contents of string and char literals replaced by `_` (so a `//` or `crate::x` inside a
string is no longer seen, while a line inside a string still counts as code) and every
`#[cfg(test)]` item blanked (tests may use anything and are not the crate's code).
"""
import re

CHAR_LITERAL = re.compile(r"'(?:\\(?:x[0-9a-fA-F]{2}|u\{[0-9a-fA-F]+\}|.)|[^\\'\n])'")
CFG_TEST = re.compile(r"#\[cfg\(test\)\]")
TEST_MOD_DECLARATION = re.compile(r"(?:pub(?:\([^)]*\))?\s+)?mod\s+(?:r#)?(\w+)\s*;")


def _blank(out: list, start: int, end: int, fill: str) -> None:
    for k in range(start, end):
        if out[k] != "\n":
            out[k] = fill


def _end_of_block_comment(text: str, i: int) -> int:
    depth, j = 1, i + 2  # Rust's block comments nest
    while j < len(text) and depth:
        if text.startswith("/*", j):
            depth, j = depth + 1, j + 2
        elif text.startswith("*/", j):
            depth, j = depth - 1, j + 2
        else:
            j += 1
    return j


def _end_of_string(text: str, quote: int) -> int:
    j = quote + 1
    while j < len(text) and text[j] != '"':
        j += 2 if text[j] == "\\" else 1
    return j


# Where a comment or a literal may start; everything between is copied as it is.
OPENING = re.compile(r"""//|/\*|(?<![\w])b?r(#*)"|(?<![\w])b(?=['"])|["']""")


def without_comments_and_literals(text: str) -> str:
    out, i, n = list(text), 0, len(text)
    while (opening := OPENING.search(text, i)) is not None:
        i = opening.start()
        if opening.group() == "//":
            end = text.find("\n", i)
            end = n if end < 0 else end
            _blank(out, i, end, " ")
        elif opening.group() == "/*":
            end = _end_of_block_comment(text, i)
            _blank(out, i, end, " ")
        elif opening.group(1) is not None:  # r"..." or r#"..."#
            close = text.find('"' + opening.group(1), opening.end())
            close = n if close < 0 else close
            _blank(out, opening.end(), close, "_")
            end = close + 1 + len(opening.group(1))
        elif opening.group() == "b":  # b"..." or b'.', read from the quote on
            end = i + 1
        elif opening.group() == '"':
            end = _end_of_string(text, i) + 1
            _blank(out, i + 1, end - 1, "_")
        elif char := CHAR_LITERAL.match(text, i):
            end = char.end()
            _blank(out, i + 1, end - 1, "_")
        else:
            end = i + 1  # the `'` of a lifetime or a label
        i = end
    return "".join(out)


def _start_of_item(code: str, i: int) -> int:
    """Where the item after an attribute ending at `i` starts, past any further attributes."""
    while True:
        i = len(code) - len(code[i:].lstrip())
        if not code.startswith("#[", i):
            return i
        depth = 0
        for j in range(i, len(code)):
            depth += {"[": 1, "]": -1}.get(code[j], 0)
            if depth == 0:
                i = j + 1
                break
        else:
            return len(code)


def _end_of_item(code: str, i: int) -> int:
    """The end of the item starting at `i`: after its `;`, or after its balanced `{ }` body."""
    stop = re.compile(r"[;{]").search(code, i)
    if not stop or stop.group() == ";":
        return stop.end() if stop else len(code)
    depth = 0
    for j in range(stop.start(), len(code)):
        depth += {"{": 1, "}": -1}.get(code[j], 0)
        if depth == 0:
            return j + 1
    return len(code)


def test_items(code: str) -> list:
    """(start, end, name of a `mod name;` declared there or None) for each `#[cfg(test)]` item."""
    items = []
    for attribute in CFG_TEST.finditer(code):
        if items and attribute.start() < items[-1][1]:
            continue  # inside a test module already
        start = _start_of_item(code, attribute.end())
        end = _end_of_item(code, start)
        declared = TEST_MOD_DECLARATION.match(code, start, end)
        items.append((attribute.start(), end, declared.group(1) if declared else None))
    return items


def split_tests(text: str) -> tuple:
    """The code without comments, literals' contents and tests, and the names of the child
    modules declared `#[cfg(test)] mod name;` (whose files are test code too)."""
    code = without_comments_and_literals(text)
    out, test_modules = list(code), set()
    for start, end, declared in test_items(code):
        _blank(out, start, end, " ")
        if declared:
            test_modules.add(declared)
    return "".join(out), test_modules
