// gaitswarm view, --log: the time bar of the log player along the bottom of the field: play or
// pause, one frame back or on, the speed (0.25x-8x), a slider to seek, the log's time and the
// game time, and the lines left out. It draws what the "log" frames say (view/log_player.hpp)
// and sends the page's controls back as {"log":{...}} through the send function view.js gives.
// window.gsLogBar.state() tells a test what the bar shows.
"use strict";

window.gsLogBar = (function () {
  const speeds = [0.25, 0.5, 1, 2, 4, 8];
  let bar = null, last = null, send = null, dragging = false;
  const shown = { frames: 0, time: 0, duration: 0, playing: false, speed: 1, problems: 0, text: "" };

  function el(tag, attrs, parent) {
    const e = document.createElement(tag);
    for (const k in attrs) e.setAttribute(k, attrs[k]);
    if (parent) parent.appendChild(e);
    return e;
  }

  // the bar, made once the first log frame comes (a live view never shows it)
  function build() {
    const style = el("style", {}, document.head);
    style.textContent =
      "#logbar { position: absolute; left: 10px; right: 10px; bottom: 10px; padding: 6px 8px; border-radius: 4px;" +
      " background: rgba(10, 16, 12, 0.82); display: flex; align-items: center; gap: 8px; font-size: 12px; }" +
      "#logbar input[type=range] { flex: 1; min-width: 80px; }" +
      "#logbar .time { white-space: nowrap; font-variant-numeric: tabular-nums; }" +
      "#logbar .problems { color: #ffb36b; white-space: nowrap; overflow: hidden; text-overflow: ellipsis; max-width: 30%; }";
    bar = el("div", { id: "logbar" }, document.getElementById("stage"));
    bar.innerHTML =
      '<button id="log-play" type="button">pause</button>' +
      '<button id="log-back" type="button" title="one frame back">&#9664;</button>' +
      '<button id="log-fwd" type="button" title="one frame on">&#9654;</button>' +
      '<select id="log-speed" title="speed">' + speeds.map(s => '<option value="' + s + '">' + s + "x</option>").join("") +
      "</select>" +
      '<input id="log-seek" type="range" min="0" max="1" step="any" value="0">' +
      '<span class="time" id="log-time"></span><span class="problems" id="log-problems"></span>';
    const seek = document.getElementById("log-seek");
    document.getElementById("log-play").onclick = () => control({ play: !(last && last.playing) });
    document.getElementById("log-back").onclick = () => control({ step: -1 });
    document.getElementById("log-fwd").onclick = () => control({ step: 1 });
    document.getElementById("log-speed").onchange = ev => control({ speed: Number(ev.target.value) });
    seek.oninput = () => { dragging = true; control({ seek: Number(seek.value) }); };
    seek.onchange = () => { dragging = false; control({ seek: Number(seek.value) }); };
    document.getElementById("log-speed").value = "1";
  }

  function control(c) { if (send) send(c); }

  function fmt(t) {
    const m = Math.floor(t / 60), s = t - 60 * m;
    return (m > 0 ? m + ":" + (s < 10 ? "0" : "") + s.toFixed(2) : s.toFixed(2)) + " s";
  }

  function apply(f, sender) {
    send = sender;
    if (!bar) build();
    last = f;
    const seek = document.getElementById("log-seek");
    seek.max = String(Math.max(f.duration, 1e-3));
    if (!dragging) seek.value = String(f.time);
    document.getElementById("log-play").textContent = f.playing ? "pause" : "play";
    const speed = document.getElementById("log-speed");
    if (Number(speed.value) !== f.speed) speed.value = String(f.speed);
    const game = f.game_time === null ? "" : " · game " + f.game_time.toFixed(2) + " s";
    const text = "log " + fmt(f.time) + " / " + fmt(f.duration) + game + " · frame " + (f.frame + 1) + "/" + f.frames +
      " (line " + f.line + ")";
    document.getElementById("log-time").textContent = text;
    document.getElementById("log-time").title = f.file + ": a frame every " + f.step + " s (" + f.step_source + ")";
    const p = document.getElementById("log-problems");
    if (f.problem_count > 0) {
      const first = f.problems[0];
      p.textContent = f.problem_count + " line" + (f.problem_count > 1 ? "s" : "") + " left out (line " + first.line + ")";
      p.title = f.problems.map(x => "line " + x.line + ": " + x.reason).join("\n");
    } else {
      p.textContent = "";
    }
    Object.assign(shown, { frames: f.frames, time: f.time, duration: f.duration, playing: f.playing, speed: f.speed,
      problems: f.problem_count, text: text, frame: f.frame, line: f.line, game_time: f.game_time });
  }

  return { apply: apply, state: () => JSON.parse(JSON.stringify(shown)) };
})();
