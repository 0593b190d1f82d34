// gaitswarm view: runs side by side (gaitswarm-view --run A --run B ...; the compare frame of
// view/frames.hpp). Draws every run's gBest curve on one plot, against evaluations or wall time
// as chosen on the page, lists the config keys in which the runs differ and says which folders
// could not be read. view.js hands it the frames; window.gsCompare.state() tells a test what it drew.
"use strict";

(function () {
  const colours = ["#ff9f1c", "#2ec4b6", "#e71d36", "#a06cd5", "#8ac926", "#1982c4", "#ffca3a", "#ff595e",
    "#f4f1de", "#6a994e"];
  const xSel = document.getElementById("compare-x");
  let last = null;
  const drawn = { runs: [], differences: 0, problems: 0, x: "evaluations" };

  const fmt = x => window.gsFormat(x);  // view.js's number format
  function esc(s) { return String(s).replace(/[&<>"']/g, c => "&#" + c.charCodeAt(0) + ";"); }
  function value(v) { return typeof v === "string" ? v : typeof v === "number" ? fmt(v) : JSON.stringify(v); }
  function seconds(s) { return s >= 120 ? (s / 60).toFixed(1) + " min" : s.toFixed(0) + " s"; }

  function apply(f) {
    last = f;
    document.getElementById("compare").classList.remove("hidden");
    draw();
  }

  function draw() {
    if (!last) return;
    const byTime = xSel.value === "seconds";
    const col = byTime ? 2 : 0;
    const runs = last.runs;
    // the legend: each run's colour, its final gBest and its round count
    let legend = "";
    runs.forEach((r, i) => {
      const end = r.rows.length ? r.rows[r.rows.length - 1] : null;
      legend += "<div><i style='background:" + colours[i % colours.length] + "'></i><b>" + esc(r.label) + "</b> " +
        (r.problem ? "<span class=bad>not shown</span>" : end ? "gBest " + fmt(end[1]) + " after " + end[0] + " evaluations, " +
          seconds(end[2]) : "no round yet") + "</div>";
    });
    document.getElementById("compare-legend").innerHTML = legend;
    const eq = last.at_equal[byTime ? "seconds" : "evaluations"];
    document.getElementById("compare-equal").textContent = eq.x === null ? "" :
      "at " + (byTime ? seconds(eq.x) : eq.x + " evaluations") + " (where every run has been): " +
      eq.values.map((v, i) => runs[i].label + " " + fmt(v)).join(" · ");
    // the differences: a column per run
    let diff = "<tr><th>key</th>" + runs.map((r, i) => "<th style='color:" + colours[i % colours.length] + "'>" +
      (i + 1) + "</th>").join("") + "</tr>";
    for (const d of last.differences) {
      diff += "<tr><td title='" + esc(d.key) + "'>" + esc(d.key) + "</td>" +
        d.values.map(v => "<td title='" + esc(value(v)) + "'>" + esc(value(v)) + "</td>").join("") + "</tr>";
    }
    if (!last.differences.length) diff += "<tr><td colspan=" + (runs.length + 1) + ">the configs are the same</td></tr>";
    diff += "<tr><td colspan=" + (runs.length + 1) + " class=hint>" + runs.map((r, i) => (i + 1) + ": " + esc(r.config)).join(" · ") + "</td></tr>";
    document.getElementById("compare-diff").innerHTML = diff;
    document.getElementById("compare-problems").innerHTML = runs.filter(r => r.problem)
      .map(r => "<div class=problem><b>" + esc(r.label) + "</b> (" + esc(r.dir) + "): " + esc(r.problem) + "</div>").join("");

    // the plot: a step curve per run
    const c = document.getElementById("compare-chart"), g = c.getContext("2d");
    const rect = c.getBoundingClientRect();
    if (rect.width > 50 && (c.width !== Math.round(rect.width) || c.height !== Math.round(rect.height))) {
      c.width = Math.round(rect.width);
      c.height = Math.round(rect.height);
    }
    const W = c.width, H = c.height, left = 64, right = 16, top = 34, bottom = 40;
    g.clearRect(0, 0, W, H);
    g.fillStyle = "#0c120e";
    g.fillRect(0, 0, W, H);
    const ys = [], xs = [];
    for (const r of runs) for (const row of r.rows) { ys.push(row[1]); xs.push(row[col]); }
    g.font = "13px sans-serif";
    g.fillStyle = "#c8d2cc";
    const walk = runs.some(r => r.walk);
    g.fillText("gBest " + (walk ? "F (higher is better)" : "fitness (lower is better)") + " against " +
      (byTime ? "wall time" : "evaluations"), left, 20);
    drawn.runs = runs.map(r => ({ label: r.label, points: r.problem ? 0 : r.rows.length, problem: r.problem }));
    drawn.differences = last.differences.length;
    drawn.problems = runs.filter(r => r.problem).length;
    drawn.x = xSel.value;
    if (!ys.length) { g.fillText("no round in any run yet", left, H / 2); return; }
    let y0 = Math.min(...ys), y1 = Math.max(...ys);
    if (y1 - y0 < 1e-12) { y0 -= 0.5; y1 += 0.5; }
    const pad = (y1 - y0) * 0.05; y0 -= pad; y1 += pad;
    const x1 = Math.max(1e-9, ...xs);
    const px = x => left + (W - left - right) * x / x1;
    const py = y => top + (H - top - bottom) * (1 - (y - y0) / (y1 - y0));
    // grid and axes
    g.strokeStyle = "#24332a";
    g.lineWidth = 1;
    for (let k = 0; k <= 4; ++k) {
      const y = y0 + (y1 - y0) * k / 4;
      g.beginPath(); g.moveTo(left, py(y)); g.lineTo(W - right, py(y)); g.stroke();
      g.fillStyle = "#8a978f";
      g.fillText(fmt(y), 6, py(y) + 4);
    }
    for (let k = 0; k <= 4; ++k) {
      const x = x1 * k / 4;
      g.textAlign = k === 0 ? "left" : k === 4 ? "right" : "center";
      g.fillText(byTime ? seconds(x) : String(Math.round(x)), px(x), H - bottom + 18);
    }
    g.textAlign = "center";
    g.fillText(byTime ? "wall time" : "evaluations", left + (W - left - right) / 2, H - 6);
    g.textAlign = "left";
    g.strokeStyle = "#3b4f42";
    g.strokeRect(left, top, W - left - right, H - top - bottom);
    runs.forEach((r, i) => {
      if (r.problem || !r.rows.length) return;
      g.strokeStyle = colours[i % colours.length];
      g.lineWidth = 2;
      g.beginPath();
      r.rows.forEach((row, k) => {
        if (k === 0) g.moveTo(px(row[col]), py(row[1]));
        else { g.lineTo(px(row[col]), py(r.rows[k - 1][1])); g.lineTo(px(row[col]), py(row[1])); }
      });
      g.stroke();
    });
  }

  xSel.onchange = draw;
  window.addEventListener("resize", draw);
  window.gsCompare = { apply, state: () => JSON.parse(JSON.stringify(drawn)) };
})();
