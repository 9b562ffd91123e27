# Worst-case stack depth from the compiler's call graphs
# (-fcallgraph-info=su writes one .ci file per object: a VCG graph with
# each function's own frame size and its call edges).
#
#   awk -v root=SYMBOL_REGEX -f tools/firmware_stack.awk $(find BUILD -name '*.ci')
#
# Prints "depth <bytes>" for the deepest path from the function whose
# (mangled) title matches `root`, then that path, one "frame <bytes> <name>"
# line per function. Indirect calls (the compiler's __indirect_call node)
# are resolved to the deepest function whose title matches `indirect`
# (default: the filter's pose-provider thunk, the only indirect call in the
# cycle). Calls to functions with no frame information (libgcc helpers)
# count as `unknown_bytes` (default 64) and are listed. Recursion is
# reported and makes the result "unbounded".
function demangle_label(label,    parts) {
  split(label, parts, "\\\\n")
  return parts[1]
}
function depth(f,    i, n, best, d, t, callees, c) {
  if (f in memo) return memo[f]
  if (f in active) { recursion = recursion " " f; return 0 }
  active[f] = 1
  best = 0
  n = split(edges[f], callees, " ")
  for (i = 1; i <= n; i++) {
    c = callees[i]
    if (c == "") continue
    if (c == "__indirect_call") {
      d = 0
      for (t in frame) if (t ~ indirect) { if (depth(t) > d) { d = depth(t); via[f, "__indirect_call"] = t } }
      if (d > best) { best = d; next_of[f] = via[f, "__indirect_call"] }
      continue
    }
    if (!(c in frame)) { unknown[c] = 1; d = unknown_bytes } else d = depth(c)
    if (d > best) { best = d; next_of[f] = c }
  }
  delete active[f]
  memo[f] = frame[f] + best
  return memo[f]
}
BEGIN {
  if (indirect == "") indirect = "PoseProvider.*_FUN"
  if (unknown_bytes == "") unknown_bytes = 64
}
/^node: / {
  if (match($0, /title: "[^"]*"/)) title = substr($0, RSTART + 8, RLENGTH - 9)
  if (match($0, /label: "[^"]*"/)) label = substr($0, RSTART + 8, RLENGTH - 9)
  # Static functions carry "file:" before the symbol; callers name them bare.
  sub(/^[^:]*\.(cpp|c|S):/, "", title)
  if (match(label, /[0-9]+ bytes \((static|dynamic|dynamic,bounded)\)/)) {
    bytes = substr(label, RSTART, RLENGTH) + 0
    if (label ~ /dynamic/ && label !~ /bounded/) dynamic[title] = 1
    if (!(title in frame) || bytes > frame[title]) frame[title] = bytes
    name[title] = demangle_label(label)
  }
}
/^edge: / {
  if (match($0, /sourcename: "[^"]*"/)) s = substr($0, RSTART + 13, RLENGTH - 14)
  if (match($0, /targetname: "[^"]*"/)) t = substr($0, RSTART + 13, RLENGTH - 14)
  sub(/^[^:]*\.(cpp|c|S):/, "", s)
  sub(/^[^:]*\.(cpp|c|S):/, "", t)
  if (index(" " edges[s] " ", " " t " ") == 0) edges[s] = edges[s] " " t
}
END {
  start = ""
  for (f in frame) if (f ~ root) { start = f; break }
  if (start == "") { print "error: no function matches " root; exit 1 }
  total = depth(start)
  print "depth " total (recursion != "" ? " unbounded(recursion:" recursion ")" : "")
  for (f = start; f != ""; f = next_of[f]) {
    printf "frame %d %s%s\n", (f in frame ? frame[f] : unknown_bytes), (f in name ? name[f] : f), (f in dynamic ? " (dynamic)" : "")
    if (!(f in next_of)) break
  }
  for (u in unknown) print "unknown " u
}
