"""The mutations of tools/fuzz_scenario.py: YAML-level changes of a committed
scenario (delete, duplicate and retype keys; huge and tiny numbers, NaN and
inf; deep nesting; anchors, aliases and alias bombs; long strings; invalid
UTF-8; NUL bytes; tags; huge matrices through {eye: N}; extends:/gains_file:
to special files) and malformed `--set` overrides. Deterministic for a seed.
Standard library only."""
import re

# --------------------------------------------------------------------------- YAML-level mutations (text based:
# no YAML library in the standard library, and the mutants must be allowed to
# be invalid YAML anyway)

KEY_LINE = re.compile(rb"^(?P<indent> *)(?P<dash>(?:- +)*)(?P<key>[A-Za-z_][A-Za-z0-9_]*|\"[^\"]*\"|'[^']*'): ?(?P<value>.*?)(?P<comment> +#.*)?$")
NUMBER = re.compile(rb"(?<![\w.])-?(?:\d+\.?\d*(?:[eE][-+]?\d+)?|\.\d+(?:[eE][-+]?\d+)?)(?![\w.])")
MATRIX_KEYS = {b"A", b"B", b"C", b"D", b"S", b"F", b"E", b"K", b"L", b"G", b"M", b"J", b"W", b"H", b"P", b"Q", b"R",
               b"adjacency", b"laplacian", b"D1", b"D2", b"Theta", b"x0", b"d0", b"z0", b"nominal"}
HUGE_NUMBERS = [b"1e308", b"-1e308", b"1.8e308", b"1e-320", b"4.9e-324", b"0", b"-0", b"-1", b"2147483648",
                b"4294967296", b"9223372036854775808", b"18446744073709551616", b"99999999999999999999",
                b"1" + b"0" * 400, b"0.1e99999", b"0x7fffffff", b"1_000", b"+5", b"007", b"1e", b"- 1"]
NAN_INF = [b".nan", b".NaN", b"nan", b".inf", b"-.inf", b"inf", b"-inf", b"+.inf", b"Infinity"]
TAGS = [b"!!str", b"!!int", b"!!float", b"!!bool", b"!!null", b"!!binary", b"!!map", b"!!seq", b"!!timestamp",
        b"!custom", b"!<tag:yaml.org,2002:str>", b"!!python/object:os.system", b"!"]
RETYPE_VALUES = [b"text", b"'0.5'", b"\"1\"", b"[1, 2]", b"{a: 1}", b"true", b"no", b"null", b"~", b"", b"[]", b"{}",
                 b"[[1, 2], [3]]", b"[[]]", b"-", b"|\n  block", b">-", b"? a", b"*undefined_alias", b"&anchor_only"]
MATRIX_VALUES = [b"{eye: 20000}", b"{eye: 100000}", b"{eye: 2147483648}", b"{eye: -1}", b"{eye: 0}", b"{eye: 2.5}",
                 b"{eye: 1e308}", b"{zeros: [100000, 100000]}", b"{zeros: [1, 4294967297]}", b"{zeros: [-1, 2]}",
                 b"{eye: 3, scale: 1e308}", b"{eye: 3, scale: .nan}", b"{diag: []}", b"{eye: 3, zeros: 3}",
                 b"{diag: [" + b", ".join([b"1"] * 5000) + b"]}", b"[" + b", ".join([b"[1]"] * 3000) + b"]"]


def alias_bomb(levels=9, width=9):
    """The "billion laughs" YAML: `levels` anchors, each a list of `width`
    aliases of the previous one (width^levels leaves in ~45*levels bytes)."""
    lines = [b"a0: &a0 [" + b",".join([b"x"] * width) + b"]"]
    for k in range(1, levels):
        lines.append(b"a%d: &a%d [" % (k, k) + b",".join([b"*a%d" % (k - 1)] * width) + b"]")
    return b"\n".join(lines) + b"\n"


def deep(n, kind):
    if kind == "list":
        return b"[" * n + b"]" * n
    return b"{a: " * n + b"1" + b"}" * n


def key_lines(lines):
    """Indices of the lines that hold a `key:`."""
    return [i for i, ln in enumerate(lines) if KEY_LINE.match(ln.rstrip(b"\r\n"))]


def block_end(lines, i):
    """End (exclusive) of the block of line i: the following lines indented
    deeper (or blank)."""
    ind = _indent(lines[i])
    j = i + 1
    while j < len(lines) and (not lines[j].strip() or _indent(lines[j]) > ind):
        j += 1
    return j


def _indent(line):
    m = re.match(rb"^( *)(- +)*", line)
    return len(m.group(0)) if m else 0


def set_value(line, value):
    """line with its value replaced (keeping indentation, dashes and key)."""
    m = KEY_LINE.match(line.rstrip(b"\r\n"))
    if not m:
        return line
    return m.group("indent") + m.group("dash") + m.group("key") + b": " + value + b"\n"


def key_paths(text):
    """[(line index, dotted --set path)] of the block-style keys of a YAML
    text (approximate: flow collections are not entered)."""
    stack = []  # (column of the children's keys, path); a list item's column is its key column - 0.5
    counters = {}
    out = []
    for i, ln in enumerate(text.split(b"\n")):
        m = KEY_LINE.match(ln)
        if not m or ln.lstrip().startswith(b"#"):
            continue
        col = len(m.group("indent")) + len(m.group("dash"))
        if m.group("dash"):
            while stack and stack[-1][0] >= col - 0.5:
                stack.pop()
            parent = stack[-1][1] if stack else ""
            n = counters.get(parent, -1) + 1
            counters[parent] = n
            stack.append((col - 0.5, "%s[%d]" % (parent, n)))
        else:
            while stack and stack[-1][0] >= col:
                stack.pop()
        parent = stack[-1][1] if stack else ""
        key = m.group("key").decode("utf-8", "replace").strip("\"'")
        path = parent + "." + key if parent else key
        out.append((i, path))
        if not m.group("value").strip():
            stack.append((col, path))
            counters.pop(path, None)
    return out


class Mutator:
    """Seeded YAML-level mutations of a scenario text (bytes)."""

    def __init__(self, rng, special):
        self.rng = rng
        self.special = special  # name -> absolute path of the special files of the work directory
        self.ops = [self.delete_key, self.duplicate_key, self.retype, self.number, self.nan_inf, self.deep,
                    self.alias, self.self_alias, self.alias_bomb, self.long_string, self.bad_utf8, self.nul,
                    self.tag, self.matrix, self.path, self.truncate, self.indent, self.swap_lines]

    def mutate(self, text):
        """(mutant, [descriptions]) with 1 to 3 mutations applied."""
        done = []
        for _ in range(self.rng.choice([1, 1, 1, 2, 3])):
            for _attempt in range(8):
                op = self.rng.choice(self.ops)
                got = op(text)
                if got is not None:
                    text, what = got
                    done.append(what)
                    break
        return text, done

    def _pick_key(self, lines, pred=None):
        idx = [i for i in key_lines(lines) if pred is None or pred(KEY_LINE.match(lines[i].rstrip(b"\r\n")))]
        return self.rng.choice(idx) if idx else None

    def _lines(self, text):
        return text.splitlines(keepends=True)

    def _with_value(self, text, value, what, pred=None):
        lines = self._lines(text)
        i = self._pick_key(lines, pred)
        if i is None:
            return None
        key = KEY_LINE.match(lines[i].rstrip(b"\r\n")).group("key").decode("utf-8", "replace")
        end = block_end(lines, i)
        lines[i:end] = [set_value(lines[i], value)]
        return b"".join(lines), "%s at line %d (%s)" % (what, i + 1, key)

    def delete_key(self, text):
        lines = self._lines(text)
        i = self._pick_key(lines)
        if i is None:
            return None
        end = block_end(lines, i)
        del lines[i:end]
        return b"".join(lines), "delete key at line %d" % (i + 1)

    def duplicate_key(self, text):
        lines = self._lines(text)
        i = self._pick_key(lines)
        if i is None:
            return None
        end = block_end(lines, i)
        lines[end:end] = lines[i:end]
        return b"".join(lines), "duplicate key at line %d" % (i + 1)

    def retype(self, text):
        return self._with_value(text, self.rng.choice(RETYPE_VALUES), "retype")

    def _numbers(self, text):
        return [m for m in NUMBER.finditer(text)
                if not text[:m.start()].rsplit(b"\n", 1)[-1].lstrip().startswith(b"#")]

    def number(self, text):
        nums = self._numbers(text)
        if not nums:
            return None
        m = self.rng.choice(nums)
        v = self.rng.choice(HUGE_NUMBERS)
        return text[:m.start()] + v + text[m.end():], "number %s -> %s" % (m.group(0).decode(), v.decode()[:20])

    def nan_inf(self, text):
        nums = self._numbers(text)
        if not nums:
            return None
        m = self.rng.choice(nums)
        v = self.rng.choice(NAN_INF)
        return text[:m.start()] + v + text[m.end():], "number %s -> %s" % (m.group(0).decode(), v.decode())

    def deep(self, text):
        n = self.rng.choice([63, 64, 65, 200, 1000, 10000, 100000])
        return self._with_value(text, deep(n, self.rng.choice(["list", "map"])), "nesting %d deep" % n)

    def alias(self, text):
        """An anchor on one value, aliased from another key (or a merge key)."""
        lines = self._lines(text)
        idx = [i for i in key_lines(lines) if KEY_LINE.match(lines[i].rstrip(b"\r\n")).group("value").strip()]
        if len(idx) < 2:
            return None
        a, b = self.rng.sample(idx, 2)
        ma = KEY_LINE.match(lines[a].rstrip(b"\r\n"))
        lines[a] = set_value(lines[a], b"&fz " + ma.group("value"))
        if self.rng.random() < 0.2:
            lines[b] = set_value(lines[b], b"*fz_undefined")
        elif self.rng.random() < 0.2:
            lines.insert(b, b" " * _indent(lines[b]) + b"<<: *fz\n")
        else:
            lines[b] = set_value(lines[b], b"*fz")
        return b"".join(lines), "alias line %d -> line %d" % (a + 1, b + 1)

    def self_alias(self, text):
        v = self.rng.choice([b"&s [1, *s]", b"&s {a: *s}", b"&s [[*s]]", b"&s [*s, *s, *s]"])
        return self._with_value(text, v, "self-referencing alias")

    def alias_bomb(self, text):
        levels = self.rng.choice([4, 6, 8, 9, 10])
        bomb = alias_bomb(levels)
        last = b"*a%d" % (levels - 1)
        got = self._with_value(text, last, "alias bomb 9^%d" % levels)
        if got is None:
            return None
        return bomb + got[0], got[1]

    def long_string(self, text):
        n = self.rng.choice([256, 4097, 30000, 100000, 1 << 20])
        c = self.rng.choice([b"x", b"*", b"(", b"\\\\", b"a-"])
        body = (c * n)[:n]
        lines = self._lines(text)
        links = [i for i, ln in enumerate(lines) if b"links:" in ln or b"name:" in ln]
        if links and self.rng.random() < 0.5:  # link selectors and names go through std::regex / identifiers
            i = self.rng.choice(links)
            prefix = self.rng.choice([b"measurement:", b"estimate:", b"actuation:", b""])
            lines[i] = set_value(lines[i], b"[\"" + prefix + body + b"\"]" if b"links" in lines[i] else b"\"" + body + b"\"")
            return b"".join(lines), "string of %d characters at line %d" % (n, i + 1)
        return self._with_value(text, b"\"" + body + b"\"", "string of %d characters" % n)

    def bad_utf8(self, text):
        junk = self.rng.choice([b"\xff", b"\xfe\xff", b"\xc3\x28", b"\xed\xa0\x80", b"\xf5\x80\x80\x80", b"\xc0\xaf",
                                b"\x80"])
        lines = self._lines(text)
        i = self._pick_key(lines)
        if i is None:
            return None
        m = KEY_LINE.match(lines[i].rstrip(b"\r\n"))
        where = self.rng.choice(["key", "value"])
        if where == "key":
            lines[i] = m.group("indent") + m.group("dash") + m.group("key") + junk + b": " + m.group("value") + b"\n"
        else:
            lines[i] = set_value(lines[i], m.group("value") + junk)
        return b"".join(lines), "invalid UTF-8 in the %s at line %d" % (where, i + 1)

    def nul(self, text):
        if self.rng.random() < 0.5:
            at = self.rng.randrange(len(text) + 1)
            return text[:at] + b"\x00" + text[at:], "NUL byte at offset %d" % at
        return self._with_value(text, b"\"a\\0b\"", "\\0 escape in a double-quoted value")

    def tag(self, text):
        lines = self._lines(text)
        i = self._pick_key(lines, lambda m: m.group("value").strip())
        if i is None:
            return None
        t = self.rng.choice(TAGS)
        m = KEY_LINE.match(lines[i].rstrip(b"\r\n"))
        lines[i] = set_value(lines[i], t + b" " + m.group("value"))
        return b"".join(lines), "tag %s at line %d" % (t.decode(), i + 1)

    def matrix(self, text):
        v = self.rng.choice(MATRIX_VALUES)
        return self._with_value(text, v, "matrix %s" % v.decode()[:30], lambda m: m.group("key") in MATRIX_KEYS)

    def path(self, text):
        target = self.rng.choice(["/dev/zero", "/dev/null", self.special["fifo"], self.special["dir"], "/",
                                  self.special["nonmap"], self.special["empty"], "a" * 300 + ".yaml",
                                  "\"x\\0y.yaml\"", "/proc/self/mem", "missing.yaml", "/etc/passwd",
                                  "\"" + "../" * 2000 + "x.yaml\"", self.special["self"]])
        key = self.rng.choice([b"extends", b"gains_file"])
        lines = self._lines(text)
        idx = [i for i in key_lines(lines) if KEY_LINE.match(lines[i].rstrip(b"\r\n")).group("key") == key]
        value = target.encode()
        if idx:
            lines[idx[0]] = set_value(lines[idx[0]], value)
        else:
            lines.insert(0, key + b": " + value + b"\n")
        return b"".join(lines), "%s: %s" % (key.decode(), target[:40])

    def truncate(self, text):
        if not text:
            return None
        at = self.rng.randrange(len(text))
        return text[:at], "truncated at byte %d" % at

    def indent(self, text):
        lines = self._lines(text)
        i = self._pick_key(lines)
        if i is None:
            return None
        d = self.rng.choice([-2, -1, 1, 2, 3])
        lines[i] = (b" " * d + lines[i]) if d > 0 else lines[i][min(-d, _indent(lines[i])):]
        return b"".join(lines), "indent %+d at line %d" % (d, i + 1)

    def swap_lines(self, text):
        lines = self._lines(text)
        if len(lines) < 2:
            return None
        a, b = self.rng.sample(range(len(lines)), 2)
        lines[a], lines[b] = lines[b], lines[a]
        return b"".join(lines), "swap lines %d and %d" % (a + 1, b + 1)


OVERRIDE_VALUES = [b"1e308", b"-1e308", b"1e-320", b".nan", b".inf", b"-1", b"0", b"99999999999999999999",
                   b"2147483648", b"&s [1, *s]", b"{eye: 100000}", b"{eye: 20000}", b"{zeros: [100000, 100000]}",
                   b"!!str 0.5", b"[", b"{", b"]", b"'", b"\"", b"*undefined", b"[[1, 2], [3]]", b"x" * 30000,
                   b"[" * 5000 + b"]" * 5000, b"{a: " * 2000 + b"1" + b"}" * 2000, b"", b"~", b"|", b"- a\n- b",
                   b"a: b: c", b"\xff\xfe", b"[\"measurement:" + b"x" * 30000 + b"\"]"]
BROKEN_OVERRIDES = ["noequals", "=5", "a..b=1", ".=1", "agents[=1", "agents[]=1", "agents[99999999999999999999].id=1",
                    "agents[-1].id=1", "agents.99999999999.id=1", "agents[1e3].id=1", "agents[0x10].id=1",
                    "attacks[0].links=[\"actuation:1->plant#2147483648\"]",
                    "attacks[0].links=[\"measurement:plant->99999999999\"]",
                    "attacks[0].links=[\"estimate:4294967296->1\"]",
                    "plant.A={eye: 100000}", "duration=&s [1, *s]", "lockstep.step_timeout=1e308",
                    "lockstep.step_timeout=1e10", "lockstep.step_timeout=-1", "lockstep.discovery_timeout=1e308",
                    "seed=18446744073709551616", "seed=-1", "step=1e-300", "duration=1e300",
                    "recording.every=4294967296", "a" + ".a" * 20000 + "=1", "agents[" + "9" * 5000 + "]=1",
                    "gains_file=/dev/zero", "extends=/dev/zero", "name=\xff"]


def random_overrides(rng, text):
    """1 to 3 --set overrides: a real key path with a hostile value, or a
    malformed override."""
    paths = [p for _, p in key_paths(text)] or ["duration"]
    out = []
    for _ in range(rng.choice([1, 1, 2, 3])):
        if rng.random() < 0.4:
            out.append(rng.choice(BROKEN_OVERRIDES))
        else:
            v = rng.choice(OVERRIDE_VALUES).decode("utf-8", "surrogateescape")
            out.append("%s=%s" % (rng.choice(paths), v))
    return out

