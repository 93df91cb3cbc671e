// Drives wipinch reports in Debian's headless Chromium (playwright-core) and validates their
// HTML with the Nu Html Checker (vnu). Usage:
//   node check.mjs --run RUN.html --run-file RUN.json --detection DETECTION.html
//     --sweep SWEEP.html --plan PLAN.html --plan-file PLAN.json --out OUT_DIR
//     [--labels SWEEP.html|SWEEP.svg …] [--figure RUN.svg …]
// The run and plan files are what the pages were written from: the model panels are checked
// against their scenarios. Each --labels file is a sweep page or a sweep figure with mark
// labels (Eq. 15, 50 %), each --figure file a run figure: no two of their texts may overlap.
// Exits non-zero with one line per failed check; writes screenshots into OUT_DIR.
import { chromium } from "playwright-core";
import { spawnSync } from "node:child_process";
import { mkdtempSync, readFileSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join, resolve, dirname } from "node:path";
import { fileURLToPath, pathToFileURL } from "node:url";
import { parseArgs } from "node:util";

const usage = "usage: node check.mjs --run RUN.html --run-file RUN.json --detection DETECTION.html --sweep SWEEP.html --plan PLAN.html --plan-file PLAN.json --out OUT_DIR [--labels FILE …] [--figure FILE …]";
let args;
try {
  args = parseArgs({ options: Object.fromEntries(["run", "run-file", "detection", "sweep", "plan", "plan-file", "out"].map((k) => [k, { type: "string" }]).concat(["labels", "figure"].map((k) => [k, { type: "string", multiple: true }]))) }).values;
} catch (e) {
  console.error(`${e.message}\n${usage}`);
  process.exit(2);
}
const { run: runHtml, detection: detectHtml, sweep: sweepHtml, plan: planHtml, out: outDir } = args;
if (![runHtml, args["run-file"], detectHtml, sweepHtml, planHtml, args["plan-file"], outDir].every(Boolean)) {
  console.error(usage);
  process.exit(2);
}
const runFile = JSON.parse(readFileSync(args["run-file"], "utf8"));
const planFile = JSON.parse(readFileSync(args["plan-file"], "utf8"));
const failures = [];
const check = (ok, what) => {
  console.log(`${ok ? "ok  " : "FAIL"} ${what}`);
  if (!ok) failures.push(what);
};

// The HTML is valid: the Nu Html Checker, errors only.
const here = dirname(fileURLToPath(import.meta.url));
const vnu = join(here, "node_modules", "vnu-jar", "build", "dist", "vnu.jar");
const v = spawnSync("java", ["-jar", vnu, "--errors-only", runHtml, detectHtml, sweepHtml, planHtml], { encoding: "utf8" });
check(v.status === 0, `vnu finds no HTML error${v.status === 0 ? "" : ": " + (v.stderr || v.stdout || String(v.error)).trim()}`);

const profile = mkdtempSync(join(tmpdir(), "wipinch-chromium-"));
// A fresh, empty profile; without the background-networking flags Chromium keeps trying
// (and failing) to reach Google's hosts on a closed network.
const browser = await chromium.launchPersistentContext(profile, {
  executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
  headless: true,
  viewport: { width: 1200, height: 1400 },
  args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
    "--disable-component-update", "--disable-sync"],
});

async function open(file, hash) {
  const page = await browser.newPage();
  const errors = [];
  const requests = [];
  page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
  page.on("pageerror", (e) => errors.push(String(e)));
  page.on("request", (r) => { if (!r.url().startsWith("file:") && !r.url().startsWith("data:")) requests.push(r.url()); });
  await page.goto(pathToFileURL(resolve(file)).href + (hash || ""));
  await page.waitForSelector("body[data-ready=true]", { timeout: 10000 });
  const loadMs = await page.evaluate(() => performance.getEntriesByType("navigation")[0].loadEventEnd || performance.now());
  return { page, errors, requests, loadMs };
}

// Pixels of a canvas within `tol` (per channel) of any of `colours` (hex), inside `rect`
// ([x, y, w, h] in CSS pixels) if given, and how far above the floor band (40 CSS px above the
// canvas's bottom edge, as viewer.js draws it) the highest of them is, in CSS pixels.
async function colourPixels(page, canvasSel, colours, tol, rect) {
  return page.evaluate(({ canvasSel, colours, tol, rect }) => {
    const c = document.querySelector(canvasSel);
    const dpr = c.width / c.clientWidth;
    const rgb = colours.map((h) => [1, 3, 5].map((k) => parseInt(h.slice(k, k + 2), 16)));
    const [x0, y0, w, h] = rect ? rect.map((v) => Math.round(v * dpr)) : [0, 0, c.width, c.height];
    const d = c.getContext("2d").getImageData(x0, y0, w, h).data;
    let n = 0, top = Infinity;
    for (let i = 0; i < d.length; i += 4) {
      if (rgb.some((q) => Math.abs(d[i] - q[0]) <= tol && Math.abs(d[i + 1] - q[1]) <= tol && Math.abs(d[i + 2] - q[2]) <= tol)) {
        n++;
        top = Math.min(top, y0 + Math.floor(i / 4 / w));
      }
    }
    return { n, all: w * h, rise: Math.round((c.height - 40 * dpr - top) / dpr) };
  }, { canvasSel, colours, tol, rect });
}

// The model panel of a view: its heading and its rows as {name: value}.
async function modelPanel(page, sel) {
  return page.evaluate((sel) => {
    const d = document.querySelector(sel + " details.model");
    if (!d) return null;
    const rows = {};
    for (const r of d.querySelectorAll("tr")) rows[r.children[0].textContent] = r.children[1].textContent;
    return { open: d.open, head: d.querySelector("summary").textContent, rows };
  }, sel);
}

// The model a scenario (as a run or plan file writes it) runs, decided here from the file
// alone: hysteretic with a 2HB (the fabric's or from 2HB/B), kinetic with a kinetic coefficient
// below its static one, else ideal (the elastic strip).
function modelOf(sc) {
  if (sc.fabric.bending_hysteresis_gf_cm_per_cm || (sc.bending && sc.bending.hysteresis_over_rigidity_per_cm)) return "hysteretic";
  const f = sc.friction || {};
  const r = f.kinetic_over_static ?? 1;
  const mu1 = sc.fabric.mu1_pad, mu2 = sc.fabric.mu2_floor;
  if ((f.mu1_kinetic ?? mu1 * r) < mu1 || (f.mu2_kinetic ?? mu2 * r) < mu2) return "kinetic";
  return "ideal";
}

// Whether a panel shows `value` (a number, in the unit the row names) for `name`.
const shows = (panel, name, value) => panel && name in panel.rows && Math.abs(parseFloat(panel.rows[name]) - value) <= 1e-3 * Math.abs(value) + 1e-12;

// Checks that the model panel of `sel` shows the model of scenario `sc` and its numbers.
async function checkModel(page, sel, sc, what) {
  const m = await modelPanel(page, sel);
  const kind = modelOf(sc);
  check(m && m.open && m.head.includes(`: ${kind} —`), `${what}: the model panel names the ${kind} model ("${m ? m.head.slice(0, 70) : "no panel"}…")`);
  const want = [
    ["max end slip after release (stands)", sc.criteria.max_end_slip_mm],
    ["segment length", sc.strip.segment_length_mm],
    ["K′ bending rigidity", sc.fabric.bending_rigidity_gf_cm2_per_cm],
    ["μ2 static, fabric–floor", sc.fabric.mu2_floor],
    ["μk/μs", (sc.friction || {}).kinetic_over_static ?? 1],
  ];
  if (kind === "hysteretic" && sc.bending.hysteresis_over_rigidity_per_cm) want.push(["2HB/B", sc.bending.hysteresis_over_rigidity_per_cm]);
  if ((sc.friction || {}).stribeck_velocity_mm_s) want.push(["v_s Stribeck velocity", sc.friction.stribeck_velocity_mm_s]);
  const wrong = want.filter(([name, v]) => !shows(m, name, v)).map(([name, v]) => `${name} ${v} shown as ${m && m.rows[name]}`);
  check(wrong.length === 0, `${what}: the model panel shows the scenario's ${want.map(([n]) => n.split(" ")[0]).join(", ")}${wrong.length ? ": " + wrong.join("; ") : ""}`);
}

// A view's time, stage and visibility.
const viewState = (page, sel) => page.evaluate((sel) => {
  const s = document.querySelector(sel);
  return { t: +s.dataset.time, stage: s.dataset.stage || s.dataset.phase, hidden: s.hidden, shown: (s.querySelector(".time") || {}).textContent };
}, sel);

// Mark labels (Eq. 15, 50 %) in each SVG of a page or figure, and every pair of its texts that
// overlap.
async function labelBoxes(file) {
  const page = await browser.newPage();
  await page.goto(pathToFileURL(resolve(file)).href);
  if (file.endsWith(".html")) await page.waitForSelector("body[data-ready=true]", { timeout: 10000 });
  const r = await page.evaluate(() => {
    const isMark = (t) => t.classList.contains("mark-label") || ["Eq. 15", "50 %"].includes(t.textContent.trim());
    const out = { labels: 0, stacked: 0, overlaps: [] };
    const svgs = document.documentElement.tagName === "svg" ? [document.documentElement] : [...document.querySelectorAll("svg.plot")];
    for (const svg of svgs) {
      const texts = [...svg.querySelectorAll("text")].filter((t) => t.textContent.trim()).map((t) => ({ text: t.textContent.trim(), mark: isMark(t), b: t.getBBox() }));
      const hit = (a, b) => a.x < b.x + b.width && b.x < a.x + a.width && a.y < b.y + b.height && b.y < a.y + a.height;
      texts.forEach((a, i) => {
        if (a.mark) out.labels++;
        texts.forEach((b, j) => {
          if (j <= i) return;
          if (a.mark && b.mark && a.b.x < b.b.x + b.b.width && b.b.x < a.b.x + a.b.width) out.stacked++;
          if (hit(a.b, b.b)) out.overlaps.push(`"${a.text}" × "${b.text}"`);
        });
      });
    }
    return out;
  });
  await page.close();
  return r;
}

try {
  // ---- the default run
  const { page, errors, requests, loadMs } = await open(runHtml);
  console.log(`run report loaded in ${loadMs.toFixed(0)} ms`);
  const run = "section[data-kind=run]";
  // It opens on the end of the wipe, the wrinkle standing under the pads, not on t = 0.
  const opening = await viewState(page, run);
  check(opening.t > 0 && opening.stage === "wipe" && !/^t = 0\.000 /.test(opening.shown), `the run opens at the end of the wipe (${JSON.stringify(opening)})`);
  const nodes = await colourPixels(page, run + " canvas.anim", ["#0969da", "#1a7f37", "#bf8700", "#116329", "#cf222e", "#8250df"], 10);
  check(nodes.n > 200 && nodes.rise > 20, `its first frame draws the cloth (${nodes.n} node pixels), its wrinkle ${nodes.rise} px above the floor`);
  await checkModel(page, run, runFile.scenario, "the run");
  const painted = await page.evaluate((sel) => {
    const c = document.querySelector(sel + " canvas.anim");
    const d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) if (d[i] < 250 || d[i + 1] < 250 || d[i + 2] < 250) n++;
    return n;
  }, run);
  check(painted > 2000, `the animation drew ${painted} non-background pixels`);
  const time = () => page.evaluate((sel) => +document.querySelector(sel).dataset.time, run);
  const t0 = await time();
  await page.click(run + " button.play");
  await page.waitForTimeout(700);
  const t1 = await time();
  check(t1 > t0, `play advances the time (${t0} s → ${t1} s)`);
  const shown = await page.textContent(run + " .time");
  check(shown.includes(t1.toFixed(3)) || (await time()) > t1, `the time display follows playback ("${shown}")`);
  await page.click(run + " button.play"); // pause
  await page.evaluate((sel) => {
    const s = document.querySelector(sel + " input.slider");
    s.value = s.max;
    s.dispatchEvent(new Event("input"));
  }, run);
  const phase = await page.evaluate((sel) => document.querySelector(sel).dataset.phase, run);
  const stage = await page.textContent(run + " .stage");
  check(phase === "settle" && stage === "settle", `the slider's end shows the settle stage (${phase}, "${stage}")`);
  const outcome = await page.textContent(run + " .outcome");
  check(/^Stands/.test(outcome) && outcome.includes("kept"), `the outcome and its reason are shown ("${outcome.slice(0, 60)}…")`);
  const series = await page.evaluate((sel) => {
    const p = document.querySelector(sel + " svg.plot[data-name=pad-forces]");
    return p ? [p.querySelectorAll("path.series").length, +p.dataset.series] : null;
  }, run);
  check(series && series[0] === 4 && series[1] === 4, `the pad-forces plot has 4 series (2 pads × normal, tangential): ${JSON.stringify(series)}`);
  await page.keyboard.press("Home");
  const h = await time();
  await page.keyboard.press("ArrowRight");
  const k1 = await time();
  check(h === 0 && k1 > h, `→ steps one frame (${h} s → ${k1} s)`);
  await page.keyboard.press("Shift+ArrowRight");
  const inspect = await page.textContent(run + " .inspect");
  check(inspect.startsWith("solver step"), `shift+→ steps to a solver step ("${inspect.slice(0, 50)}…")`);
  await page.keyboard.press("ArrowLeft");
  const k2 = await time();
  check(k2 <= k1 + 1e-9, `← steps back (${k2} s)`);
  // Forces on demand, mid-wipe, then the screenshot of the run view.
  await page.evaluate((sel) => {
    const s = document.querySelector(sel + " input.slider");
    s.value = String(Math.round(+s.max * 0.5));
    s.dispatchEvent(new Event("input"));
  }, run);
  await page.check(run + " input.show-forces");
  await page.screenshot({ path: join(outDir, "run.png"), fullPage: true });
  check(errors.length === 0, `no console errors in the run report${errors.length ? ": " + errors.join("; ") : ""}`);
  check(requests.length === 0, `the run report requests nothing from a network${requests.length ? ": " + requests.join(", ") : ""}`);
  await page.close();

  // ---- a link to the run at a time; the hash follows playback once it stops
  const linked = await open(runHtml, "#tab=run&t=1.5");
  const at = await viewState(linked.page, run);
  check(Math.abs(at.t - 1.5) <= 0.0101 && at.shown === "t = 1.500 s", `#tab=run&t=1.5 opens the run at t = 1.5 s (${at.t} s, "${at.shown}")`);
  await linked.page.evaluate(() => {
    window.replaced = 0;
    const replace = history.replaceState.bind(history);
    history.replaceState = (...a) => { window.replaced++; return replace(...a); };
  });
  await linked.page.click(run + " button.play");
  await linked.page.waitForTimeout(700);
  await linked.page.click(run + " button.play");
  await linked.page.waitForTimeout(600);
  const after = await linked.page.evaluate((sel) => ({ t: +document.querySelector(sel).dataset.time, hash: location.hash, replaced: window.replaced }), run);
  check(after.t > 1.5 && after.hash === `#tab=run&t=${+after.t.toFixed(3)}` && after.replaced === 1, `after playing, the hash says where it stopped, written once (${JSON.stringify(after)})`);
  check(linked.errors.length === 0, `no console errors in the linked run report${linked.errors.length ? ": " + linked.errors.join("; ") : ""}`);
  await linked.page.close();

  // ---- a detection
  const d = await open(detectHtml);
  const cands = await d.page.evaluate(() => document.querySelectorAll("section[data-kind=detection] g.cand").length);
  const rows = await d.page.evaluate(() => document.querySelectorAll("section[data-kind=detection] table.candidates tr[data-rank]").length);
  check(cands > 0 && cands === rows, `the detection shows its candidates (${cands} drawn, ${rows} in the table)`);
  const outline = await d.page.evaluate(() => document.querySelectorAll("section[data-kind=detection] polyline.outline").length);
  check(outline > 0, `the detection shows the fabric outline (${outline} loops)`);
  await d.page.hover("section[data-kind=detection] g.cand[data-rank='1'] circle:last-of-type");
  const tip = await d.page.evaluate(() => { const t = document.getElementById("tooltip"); return t.hidden ? "" : t.textContent; });
  check(tip.startsWith("rank 1") && tip.includes("margin"), `hovering the best candidate shows its numbers ("${tip.split("\n")[0]}")`);
  await d.page.screenshot({ path: join(outDir, "detection.png"), fullPage: true });
  check(d.errors.length === 0, `no console errors in the detection report${d.errors.length ? ": " + d.errors.join("; ") : ""}`);
  await d.page.close();

  // ---- a sweep
  const s = await open(sweepHtml);
  const plots = await s.page.evaluate(() => [...document.querySelectorAll("section[data-kind=sweep] svg.plot")].map((p) => p.querySelectorAll("path.series").length));
  check(plots.length > 0 && plots.every((n) => n >= 1), `the sweep shows a success-rate plot per row (${JSON.stringify(plots)} series)`);
  const sm = await modelPanel(s.page, "section[data-kind=sweep]");
  check(sm && /: (ideal|kinetic|hysteretic) —/.test(sm.head) && "trials per cell" in sm.rows && "ρ areal weight" in sm.rows, `the sweep's model panel names its model, its fabric's parameters and the grid ("${sm ? sm.head.slice(0, 60) : "no panel"}…")`);
  await s.page.screenshot({ path: join(outDir, "sweep.png"), fullPage: true });
  check(s.errors.length === 0, `no console errors in the sweep report${s.errors.length ? ": " + s.errors.join("; ") : ""}`);
  await s.page.close();

  // ---- the sweeps' mark labels never overlap each other or any other text (the --labels files
  // put the 50 % length on Eq. 15's, so that some must stack)
  for (const file of [sweepHtml].concat(args.labels || [])) {
    const b = await labelBoxes(file);
    const worst = file !== sweepHtml;
    check(b.labels > 0 && b.overlaps.length === 0 && (!worst || b.stacked > 0), `${file.split("/").pop()}: ${b.labels} mark labels, ${b.stacked} stacked above another, no two texts overlapping${b.overlaps.length ? ": " + b.overlaps.join(", ") : ""}`);
  }
  // ---- nor do the run figures' texts (a short stage's name stacks below its neighbour's)
  for (const file of args.figure || []) {
    const b = await labelBoxes(file);
    check(b.overlaps.length === 0, `${file.split("/").pop()}: no two texts overlapping${b.overlaps.length ? ": " + b.overlaps.join(", ") : ""}`);
  }

  // ---- a plan, with its trial
  const p = await open(planHtml);
  const plan = "section[data-kind=plan]";
  const planPainted = await p.page.evaluate((sel) => {
    const c = document.querySelector(sel + " canvas.side");
    const d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) if (d[i] < 250 || d[i + 1] < 250 || d[i + 2] < 250) n++;
    return n;
  }, plan);
  check(planPainted > 2000, `the plan's side view drew ${planPainted} non-background pixels`);
  // It opens at the start of the wipe: the pads on the cloth, the cloth solid (as pressed).
  const planOpen = await p.page.evaluate((sel) => { const s = document.querySelector(sel); return { t: +s.dataset.time, stage: s.dataset.stage, cloth: s.dataset.cloth }; }, plan);
  const padFill = await colourPixels(p.page, plan + " canvas.side", ["#afb8c1"], 3);
  const solid = await colourPixels(p.page, plan + " canvas.side", ["#8c959f"], 4);
  check(planOpen.t > 0 && planOpen.stage === "(c) wipe" && planOpen.cloth === "flat" && padFill.n > 500 && solid.n > 200, `the plan opens at the start of (c) with both pads (${padFill.n} px) on the solid cloth (${solid.n} px): ${JSON.stringify(planOpen)}`);
  await checkModel(p.page, plan, planFile.scenario, "the plan");
  await checkModel(p.page, "section[data-kind=run]", planFile.scenario, "the plan's trial");
  // In (g), where pad j comes lowest onto the blade, the cloth is the trial's end shape, dashed
  // and faded, labelled as the settle's shape (the trial's tab plays (f)–(h)), and pad j is
  // drawn over it.
  const g = await p.page.evaluate((sel) => {
    const P = JSON.parse(document.getElementById("wipinch-data").textContent)[0];
    const st = P.stages.find((s) => s.phase.startsWith("(g)"));
    let k = -1;
    P.t_s.forEach((t, j) => { if (t >= st.start_s - 1e-9 && t < st.end_s - 1e-9 && (k < 0 || P.side.points[j][3] < P.side.points[k][3])) k = j; });
    const slider = document.querySelector(sel + " input.slider");
    slider.value = String(k);
    slider.dispatchEvent(new Event("input"));
    const s = document.querySelector(sel);
    return { k, stage: s.dataset.stage, cloth: s.dataset.cloth, note: s.querySelector(".cloth-note").textContent, pads: JSON.parse(s.querySelector("canvas.side").dataset.pads) };
  }, plan);
  check(g.stage === "(g) pinch" && g.cloth === "as-settled" && g.note.includes("plays (f)–(h) simulated"), `in (g) the cloth is labelled as the settle's shape (${g.stage}, ${g.cloth}: "${g.note}")`);
  // The cloth's colours: solid (#8c959f) and at the dashed line's 45 % over white (#cbcfd4);
  // counted below the canvas's labels (their anti-aliased grey passes near the solid colour).
  const [solidCloth, fadedCloth] = [["#8c959f"], ["#cbcfd4"]];
  const below = await p.page.evaluate((sel) => { const c = document.querySelector(sel + " canvas.side"); return [0, 44, c.clientWidth, c.clientHeight - 44]; }, plan);
  // The fingertips' anti-aliased outlines (#424a53 over #afb8c1) pass near the solid colour
  // where an edge falls between pixel rows: those 2 px around each fingertip are not counted.
  let gSolidAt = (await colourPixels(p.page, plan + " canvas.side", solidCloth, 4, below)).n;
  for (const [x, y, w, h] of g.pads) {
    gSolidAt -= (await colourPixels(p.page, plan + " canvas.side", solidCloth, 4, [x - 2, y - 2, w + 4, h + 4])).n;
  }
  const gFaded = await colourPixels(p.page, plan + " canvas.side", fadedCloth, 10, below);
  check(gSolidAt < 20 && gFaded.n > 100, `in (g) the cloth is drawn faded (${gFaded.n} faded px, ${gSolidAt} solid off the fingertips)`);
  const [jx, jy, jw, jh] = g.pads[1];
  const inner = [jx + 2, jy + 2, jw - 4, jh - 4];
  const padPx = await colourPixels(p.page, plan + " canvas.side", ["#afb8c1"], 2, inner);
  const clothIn = await colourPixels(p.page, plan + " canvas.side", solidCloth.concat(fadedCloth), 10, inner);
  const clothAt = await colourPixels(p.page, plan + " canvas.side", fadedCloth, 10, [jx - 4, jy - 4, jw + 8, jh + 8]);
  check(clothIn.n === 0 && padPx.n > 0.8 * padPx.all && clothAt.n > 0, `pad j is drawn over the cloth, which reaches its edge (${clothAt.n} px) and never shows inside it (${clothIn.n} of ${padPx.all} px; ${padPx.n} are the pad's)`);
  const planPlots = await p.page.evaluate((sel) => [...document.querySelectorAll(sel + " svg.plot")].map((q) => q.querySelectorAll("path.series").length), plan);
  check(JSON.stringify(planPlots) === "[3,1,3,2]", `the plan plots the 9 joints in 4 plots (${JSON.stringify(planPlots)} series)`);
  const stageRows = await p.page.evaluate((sel) => document.querySelectorAll(sel + " table.stages tr").length - 1, plan);
  const checkRows = await p.page.evaluate((sel) => document.querySelectorAll(sel + " table.checks tr").length - 1, plan);
  check(stageRows === 8 && checkRows >= 10, `the plan lists its 8 stages and ${checkRows} checks`);
  await p.page.evaluate((sel) => {
    const s = document.querySelector(sel + " input.slider");
    s.value = String(Math.round(+s.max * 0.5));
    s.dispatchEvent(new Event("input"));
  }, plan);
  const midStage = await p.page.evaluate((sel) => document.querySelector(sel).dataset.stage, plan);
  await p.page.keyboard.press("End");
  const endStage = await p.page.evaluate((sel) => document.querySelector(sel).dataset.stage, plan);
  check(/^\([a-h]\)/.test(midStage) && endStage === "(h) done", `the slider and End walk the stages ("${midStage}" mid-way, "${endStage}" at the end)`);
  const tabs = await p.page.evaluate(() => [...document.querySelectorAll("section.view")].map((v) => v.dataset.kind).join(","));
  check(tabs === "plan,run", `the plan's report holds the plan and its simulated trial (${tabs})`);
  await p.page.screenshot({ path: join(outDir, "plan.png"), fullPage: true });
  check(p.errors.length === 0, `no console errors in the plan report${p.errors.length ? ": " + p.errors.join("; ") : ""}`);
  check(p.requests.length === 0, `the plan report requests nothing from a network${p.requests.length ? ": " + p.requests.join(", ") : ""}`);
  await p.page.close();

  // ---- links into the plan's report: a tab and a time on load, on hashchange, and back
  const l = await open(planHtml, "#tab=run&t=0.5");
  const trialAt = await viewState(l.page, "section[data-tab=run]");
  const planHidden = (await viewState(l.page, plan)).hidden;
  check(!trialAt.hidden && planHidden && Math.abs(trialAt.t - 0.5) <= 0.0101, `#tab=run&t=0.5 opens the trial's tab at t = 0.5 s (${JSON.stringify(trialAt)})`);
  // A time inside (g): the middle of its stage, to the 0.01 s a link carries.
  const tG = await l.page.evaluate(() => { const st = JSON.parse(document.getElementById("wipinch-data").textContent)[0].stages.find((s) => s.phase.startsWith("(g)")); return Math.round((st.start_s + st.end_s) * 50) / 100; });
  await l.page.evaluate((t) => { location.hash = `#tab=plan&t=${t}`; }, tG);
  await l.page.waitForTimeout(200);
  const planAt = await viewState(l.page, plan);
  const nearestG = await l.page.evaluate((tg) => JSON.parse(document.getElementById("wipinch-data").textContent)[0].t_s.reduce((a, b) => (Math.abs(b - tg) < Math.abs(a - tg) ? b : a)), tG);
  check(!planAt.hidden && planAt.t === nearestG && /^\(g\)/.test(planAt.stage), `a new hash #tab=plan&t=${tG} shows the plan at its point nearest ${tG} s (${planAt.t} s, "${planAt.stage}")`);
  const depth = await l.page.evaluate(() => history.length);
  await l.page.keyboard.press("End");
  await l.page.waitForTimeout(600);
  const end = await l.page.evaluate((sel) => ({ t: +document.querySelector(sel).dataset.time, hash: location.hash }), plan);
  check(end.hash === `#tab=plan&t=${+end.t.toFixed(3)}`, `End moves the hash to the plan's end (${end.hash})`);
  await l.page.click("nav button[data-tab=run]");
  const back = await l.page.evaluate(() => ({ hash: location.hash, depth: history.length }));
  check(back.hash.startsWith("#tab=run&t=") && back.depth === depth, `a click on the trial's tab names it in the hash without a new history entry (${JSON.stringify(back)}, ${depth} before)`);
  check(l.errors.length === 0, `no console errors in the linked plan report${l.errors.length ? ": " + l.errors.join("; ") : ""}`);
  await l.page.close();
} finally {
  await browser.close();
  rmSync(profile, { recursive: true, force: true });
}
if (failures.length) {
  console.error(`${failures.length} browser checks failed`);
  process.exit(1);
}
console.log(`all browser checks passed; screenshots in ${outDir}`);
