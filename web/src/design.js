// The design object of `fourarc design --json` ({inputs, results, warnings}) from the library's echo
// (src/design.scad), and the design's TOML. Plain JS, no DOM.

/** A number sent as "+c1:c2:c3:e" (mantissa in 5-digit chunks, exponent) or "0" / "null". */
export function exactNumber(text) {
  if (text === "null") return null;
  if (text === "0") return 0;
  const [c1, c2, c3, e] = text.slice(1).split(":").map(Number);
  const m = c1 * 1e-4 + c2 * 1e-9 + c3 * 1e-14;
  const v = Number((m * 10 ** e).toPrecision(15));
  return text[0] === "-" ? -v : v;
}

/** Typed inputs (as `fourarc design --json` prints them) from the parameter-set strings. */
export function typedInputs(controls, values) {
  const inputs = {};
  for (const c of controls) {
    const raw = values[c.name];
    if (c.kind === "choice" || c.kind === "text") inputs[c.name] = raw;
    else {
      const v = Number(raw);
      inputs[c.name] = "unset" in c && v === c.unset ? null : v;
    }
  }
  return inputs;
}

/** {inputs, results, warnings} plus the assembly heights (layout) from the report's echo lines. */
export function parseReport(echo, controls, values) {
  const results = {};
  const layout = {};
  for (const line of echo.split("\n")) {
    const m = line.match(/^ECHO: "FA\|(\w+)\|(\w+)\|(.*)"$/);
    if (!m) continue;
    if (m[1] === "results") results[m[2]] = exactNumber(m[3]);
    else if (m[1] === "layout") layout[m[2]] = exactNumber(m[3]);
    else layout[m[2]] = m[3];
  }
  return { design: { inputs: typedInputs(controls, values), results, warnings: [] }, layout };
}

/** The design as a flat TOML file (unset optional parameters left out), as examples/*.toml. */
export function designToml(controls, values, name) {
  const lines = [`# fourarc design "${name}", from the web configurator`];
  for (const c of controls) {
    const raw = values[c.name];
    if ("unset" in c && Number(raw) === c.unset) continue;
    if (c.kind === "choice" || c.kind === "text") lines.push(`${c.name} = ${JSON.stringify(String(raw))}`);
    else if (c.kind === "int") lines.push(`${c.name} = ${Number(raw)}`);
    else lines.push(`${c.name} = ${Number.isInteger(Number(raw)) ? Number(raw).toFixed(1) : Number(raw)}`);
  }
  return lines.join("\n") + "\n";
}

/** Parameter and message of a failed library assert ("name: reason"), or null. */
export function assertMessage(lines) {
  for (const line of lines) {
    const m = line.match(/Assertion .* failed: "(\w+): (.*)"/);
    if (m) return { param: m[1], message: `${m[1]}: ${m[2]}` };
  }
  return null;
}
