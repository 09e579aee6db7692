"""A reader of OpenFOAM-syntax dictionaries that keeps the file and line of every entry.

Reads comments, the FoamFile header, nested dictionaries, lists, strings and dimensioned
values. A file holding #include, #includeEtc or $macro directives is first expanded by the
project's sphDictionary (-expand), when it is on PATH, so that the whole OpenFOAM syntax
reads as the solver reads it.
"""

import os
import shutil
import subprocess


class DictError(Exception):
    """Bad input: the message names the file and the line."""

    def __init__(self, file, line, what):
        where = "%s, line %d" % (file, line) if line else file
        super().__init__("%s: %s" % (where, what))
        self.file, self.line, self.what = file, line, what


class Token:
    __slots__ = ("text", "line", "quoted")

    def __init__(self, text, line, quoted=False):
        self.text, self.line, self.quoted = text, line, quoted


class Entry:
    """keyword value; where value is a list of items: str (a word or number as written),
    Str (a quoted string) or list (a parenthesised list)."""

    def __init__(self, keyword, value, file, line):
        self.keyword, self.value, self.file, self.line = keyword, value, file, line


class Str(str):
    """A quoted string token (a word that cannot be a keyword's value of another type)."""


class Dict:
    """keyword -> Entry or Dict, in the order of the file; the last of a repeated keyword wins."""

    def __init__(self, file, line):
        self.file, self.line = file, line
        self.entries = {}

    def __contains__(self, key):
        return key in self.entries

    def get(self, key):
        return self.entries.get(key)

    def keys(self):
        return list(self.entries)


_punctuation = "{}();[]"


def tokenize(text, file):
    tokens, i, line, n = [], 0, 1, len(text)
    while i < n:
        c = text[i]
        if c == "\n":
            line += 1
            i += 1
        elif c.isspace():
            i += 1
        elif text.startswith("//", i):
            j = text.find("\n", i)
            i = n if j < 0 else j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            if j < 0:
                raise DictError(file, line, "a /* comment is not closed")
            line += text.count("\n", i, j)
            i = j + 2
        elif c == '"':
            j, start = i + 1, line
            while j < n and text[j] != '"':
                if text[j] == "\\":
                    j += 1
                elif text[j] == "\n":
                    line += 1
                j += 1
            if j >= n:
                raise DictError(file, start, "a quoted string is not closed")
            tokens.append(Token(text[i + 1:j], start, True))
            i = j + 1
        elif c in _punctuation:
            tokens.append(Token(c, line))
            i += 1
        else:
            j = i
            while j < n and not text[j].isspace() and text[j] not in _punctuation and text[j] != '"' \
                    and not text.startswith("//", j) and not text.startswith("/*", j):
                j += 1
            tokens.append(Token(text[i:j], line))
            i = j
    return tokens


class _Parser:
    def __init__(self, tokens, file):
        self.tokens, self.file, self.at = tokens, file, 0

    def peek(self):
        return self.tokens[self.at] if self.at < len(self.tokens) else None

    def take(self):
        t = self.peek()
        self.at += 1
        return t

    def last_line(self):
        return self.tokens[-1].line if self.tokens else 1

    def dictionary(self, line, closing):
        d = Dict(self.file, line)
        while True:
            t = self.peek()
            if t is None:
                if closing:
                    raise DictError(self.file, line, "the dictionary opened here is not closed with '}'")
                return d
            if t.text == "}" and not t.quoted:
                if not closing:
                    raise DictError(self.file, t.line, "'}' closes no dictionary")
                self.take()
                return d
            if t.quoted or t.text in _punctuation:
                raise DictError(self.file, t.line, "expected a keyword, found '%s'" % t.text)
            self.take()
            nxt = self.peek()
            if nxt is not None and nxt.text == "{" and not nxt.quoted:
                self.take()
                d.entries[t.text] = self.dictionary(t.line, True)
                d.entries[t.text].keyword = t.text
            else:
                d.entries[t.text] = Entry(t.text, self.value(t), self.file, t.line)

    def value(self, key):
        items = []
        while True:
            t = self.take()
            if t is None:
                raise DictError(self.file, key.line, "the entry '%s' does not end with ';'" % key.text)
            if t.quoted:
                items.append(Str(t.text))
            elif t.text == ";":
                return items
            elif t.text == "(":
                items.append(self.list(t))
            elif t.text == "[":
                self.dimensions(t)
            elif t.text in "{})]":
                raise DictError(self.file, t.line,
                                "unexpected '%s' in the entry '%s' (a missing ';'?)" % (t.text, key.text))
            else:
                items.append(t.text)

    def list(self, opening):
        items = []
        while True:
            t = self.take()
            if t is None:
                raise DictError(self.file, opening.line, "the list opened here is not closed with ')'")
            if t.quoted:
                items.append(Str(t.text))
            elif t.text == ")":
                return items
            elif t.text == "(":
                items.append(self.list(t))
            elif t.text in "{}[];":
                raise DictError(self.file, t.line, "unexpected '%s' inside a list" % t.text)
            else:
                items.append(t.text)

    def dimensions(self, opening):
        while True:
            t = self.take()
            if t is None:
                raise DictError(self.file, opening.line, "the dimensions opened here are not closed with ']'")
            if t.text == "]":
                return


def _needs_expansion(tokens):
    return any(not t.quoted and (t.text.startswith("#") or t.text.startswith("$")) for t in tokens)


def _expanded(file):
    tool = shutil.which("sphDictionary")
    if tool is None:
        return None
    run = subprocess.run([tool, file, "-expand"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         universal_newlines=True)
    if run.returncode != 0:
        raise DictError(file, 0, "sphDictionary could not expand it:\n" + run.stdout.strip())
    return run.stdout


def read(file):
    """The dictionary of `file`; DictError naming the file and line for bad syntax."""
    try:
        with open(file) as f:
            text = f.read()
    except OSError as e:
        raise DictError(file, 0, "cannot be read (%s)" % e.strerror)
    tokens = tokenize(text, file)
    shown = file
    if _needs_expansion(tokens):
        first = next(t for t in tokens if not t.quoted and t.text[:1] in "#$")
        expanded = _expanded(file)
        if expanded is None:
            raise DictError(file, first.line, "'%s' needs sphDictionary on PATH to be expanded "
                            "(source etc/bashrc of pcisphFoam)" % first.text)
        shown = file + " (as expanded by sphDictionary -expand)"
        tokens = tokenize(expanded, shown)
    d = _Parser(tokens, shown).dictionary(1, False)
    d.entries.pop("FoamFile", None)
    return d


def relative(path):
    try:
        return os.path.relpath(path)
    except ValueError:
        return path
