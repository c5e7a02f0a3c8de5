"""Tiny parser for B-Human's streamable config syntax (key = value; {} structs, [] arrays); used by convert_bhuman.py."""
import re, sys, json
TOK = re.compile(r'\s*(?:(//[^\n]*)|(/\*.*?\*/)|([{}\[\];,=])|("(?:[^"\\]|\\.)*")|([^\s{}\[\];,=]+))', re.S)
def tokens(s):
    pos = 0
    out = []
    while pos < len(s):
        m = TOK.match(s, pos)
        if not m or m.end() == pos:
            if s[pos:].strip() == "": break
            raise ValueError(s[pos:pos+40])
        pos = m.end()
        if m.group(1) or m.group(2): continue
        out.append(m.group(3) or m.group(4) or m.group(5))
    return out
def atom(t):
    if t.endswith("deg"):
        try: return float(t[:-3])
        except ValueError: pass
    try: return float(t)
    except ValueError: return t
def parse(s):
    toks = tokens(s); i = 0
    def value():
        nonlocal i
        t = toks[i]
        if t == "{":
            i += 1; d = {}
            while toks[i] != "}":
                k = toks[i]; assert toks[i+1] == "=", toks[i:i+3]; i += 2
                d[k] = value(); assert toks[i] == ";", toks[i-3:i+2]; i += 1
            i += 1; return d
        if t == "[":
            i += 1; a = []
            while toks[i] != "]":
                a.append(value())
                if toks[i] == ",": i += 1
            i += 1; return a
        i += 1; return atom(t)
    d = {}
    while i < len(toks):
        k = toks[i]; i += 2; d[k] = value(); i += 1
    return d
if __name__ == "__main__":
    print(json.dumps(parse(open(sys.argv[1]).read()), indent=1))
