// fishpolo replay player: draws window.FISHPOLO_SCENE on a canvas. No network, no libraries.
"use strict";
(function () {
  const S = window.FISHPOLO_SCENE;
  const body = document.body;
  const canvas = document.getElementById("tank");
  const ctx = canvas.getContext("2d");
  const slider = document.getElementById("step");
  const playButton = document.getElementById("play");
  const speedSelect = document.getElementById("speed");
  const label = document.getElementById("label");
  const eventList = document.getElementById("events");
  const frames = S.frames;
  const count = frames.length;

  const hx = S.tank[0];
  const hy = S.tank[1];
  const xmin = Math.min(-hx, S.gate[0]);
  const xmax = Math.max(hx, S.gate[2]);
  const ymin = Math.min(-hy, S.gate[1]);
  const ymax = Math.max(hy, S.gate[3]);
  const pad = 24;
  const scale = Math.min(
    (canvas.width - 2 * pad) / (xmax - xmin),
    (canvas.height - 2 * pad) / (ymax - ymin)
  );
  const ox = (canvas.width - scale * (xmax - xmin)) / 2 - scale * xmin;
  const oy = (canvas.height - scale * (ymax - ymin)) / 2 + scale * ymax;
  const px = (x) => ox + scale * x;
  const py = (y) => oy - scale * y;

  let index = 0;
  let drawn = 0;
  let playing = S.autoplay;
  let carry = 0;
  let lastTime = null;

  function drawTank() {
    ctx.fillStyle = "#f4f6f8";
    ctx.fillRect(0, 0, canvas.width, canvas.height);
    ctx.fillStyle = "#cfe8f7";
    ctx.fillRect(px(-hx), py(hy), 2 * hx * scale, 2 * hy * scale);
    const g = S.gate;
    ctx.fillStyle = "#fde7c6";
    ctx.fillRect(px(g[0]), py(g[3]), (g[2] - g[0]) * scale, (g[3] - g[1]) * scale);
    ctx.strokeStyle = "#8a6d3b";
    ctx.lineWidth = 2;
    ctx.strokeRect(px(g[0]), py(g[3]), (g[2] - g[0]) * scale, (g[3] - g[1]) * scale);
    ctx.strokeStyle = "#20303c";
    ctx.lineWidth = 3;
    ctx.strokeRect(px(-hx), py(hy), 2 * hx * scale, 2 * hy * scale);
    ctx.strokeStyle = "rgba(32,48,60,0.25)";
    ctx.lineWidth = 1;
    ctx.setLineDash([6, 6]);
    ctx.beginPath();
    ctx.moveTo(px(0), py(hy));
    ctx.lineTo(px(0), py(-hy));
    ctx.stroke();
    ctx.setLineDash([]);
  }

  function drawDisk(frame) {
    ctx.beginPath();
    ctx.arc(px(frame[1]), py(frame[2]), Math.max(2, S.disk_radius * scale), 0, 2 * Math.PI);
    ctx.fillStyle = "#f39c12";
    ctx.fill();
    ctx.strokeStyle = "#7e5109";
    ctx.lineWidth = 1.5;
    ctx.stroke();
  }

  function drawFish(style, pose) {
    const x = pose[0];
    const y = pose[1];
    const h = pose[2];
    const c = Math.cos(h);
    const s = Math.sin(h);
    const nose = [x + c * style.nose, y + s * style.nose];
    const tail = [];
    for (let k = 3; k + 1 < pose.length; k += 2) {
      tail.push([pose[k], pose[k + 1]]);
    }
    const joint = tail.length > 0 ? tail[0] : [x - c * style.nose, y - s * style.nose];
    const width = style.width * scale;

    // Tail links: taper from the body width to a thin tip, so the undulation reads at a glance.
    ctx.strokeStyle = style.colour;
    ctx.lineCap = "round";
    let prev = joint;
    for (let k = 1; k < tail.length; k += 1) {
      ctx.lineWidth = Math.max(1.5, width * (0.75 - (0.5 * (k - 1)) / Math.max(1, tail.length - 1)));
      ctx.beginPath();
      ctx.moveTo(px(prev[0]), py(prev[1]));
      ctx.lineTo(px(tail[k][0]), py(tail[k][1]));
      ctx.stroke();
      prev = tail[k];
    }
    if (tail.length >= 2) {
      const a = tail[tail.length - 2];
      const b = tail[tail.length - 1];
      const dx = b[0] - a[0];
      const dy = b[1] - a[1];
      const len = Math.hypot(dx, dy) || 1;
      const nx = -dy / len;
      const ny = dx / len;
      const fin = style.width * 0.9;
      ctx.beginPath();
      ctx.moveTo(px(b[0] - (dx / len) * fin * 0.3), py(b[1] - (dy / len) * fin * 0.3));
      ctx.lineTo(px(b[0] + (dx / len) * fin * 0.5 + nx * fin), py(b[1] + (dy / len) * fin * 0.5 + ny * fin));
      ctx.lineTo(px(b[0] + (dx / len) * fin * 0.5 - nx * fin), py(b[1] + (dy / len) * fin * 0.5 - ny * fin));
      ctx.closePath();
      ctx.fillStyle = style.colour;
      ctx.fill();
    }

    // Rigid head: an ellipse from the nose to the first tail joint.
    const mx = (nose[0] + joint[0]) / 2;
    const my = (nose[1] + joint[1]) / 2;
    const length = Math.hypot(nose[0] - joint[0], nose[1] - joint[1]);
    const angle = Math.atan2(nose[1] - joint[1], nose[0] - joint[0]);
    ctx.save();
    ctx.translate(px(mx), py(my));
    ctx.rotate(-angle);
    ctx.beginPath();
    ctx.ellipse(0, 0, Math.max(3, (length / 2) * scale), Math.max(2, width / 2), 0, 0, 2 * Math.PI);
    ctx.fillStyle = style.colour;
    ctx.fill();
    ctx.strokeStyle = "#111";
    ctx.lineWidth = 1;
    ctx.stroke();
    ctx.beginPath();
    ctx.arc(Math.max(3, (length / 2) * scale) * 0.6, 0, Math.max(1.5, width * 0.12), 0, 2 * Math.PI);
    ctx.fillStyle = "#fff";
    ctx.fill();
    ctx.restore();

    ctx.fillStyle = "#111";
    ctx.font = "bold 13px sans-serif";
    ctx.fillText(style.label, px(x) + 10, py(y) - 10);
  }

  function showEvents(step) {
    const shown = [];
    for (let k = S.events.length - 1; k >= 0 && shown.length < 8; k -= 1) {
      if (S.events[k][0] <= step) {
        shown.push("step " + S.events[k][0] + ": " + S.events[k][1]);
      }
    }
    eventList.textContent = shown.join("\n");
  }

  function draw(i) {
    const frame = frames[i];
    drawTank();
    drawDisk(frame);
    for (let f = 0; f < S.fish.length; f += 1) {
      drawFish(S.fish[f], frame[3 + f]);
    }
    const step = frame[0];
    label.textContent =
      "step " + step + " / " + frames[count - 1][0] + "  (t = " + (step * S.dt).toFixed(1) + " s)" +
      (i === count - 1 ? "  \u2014 " + S.result : "");
    showEvents(step);
    drawn += 1;
    body.dataset.framesDrawn = String(drawn);
    body.dataset.frame = String(i);
  }

  function setPlaying(on) {
    playing = on;
    playButton.textContent = on ? "Pause" : "Play";
    lastTime = null;
    carry = 0;
  }

  function tick() {
    if (!playing) {
      return;
    }
    const now = performance.now();
    if (lastTime === null) {
      lastTime = now;
      return;
    }
    carry += ((now - lastTime) / 1000) * Number(speedSelect.value);
    lastTime = now;
    const advance = Math.floor(carry / S.dt);
    if (advance > 0) {
      carry -= advance * S.dt;
      index = Math.min(count - 1, index + advance);
      slider.value = String(index);
      draw(index);
      if (index >= count - 1) {
        setPlaying(false);
      }
    }
  }

  slider.max = String(count - 1);
  slider.addEventListener("input", () => {
    index = Number(slider.value);
    draw(index);
  });
  playButton.addEventListener("click", () => {
    if (!playing && index >= count - 1) {
      index = 0;
    }
    setPlaying(!playing);
  });
  // Space plays or pauses; the arrow keys step one frame (ten with Shift) while paused.
  document.addEventListener("keydown", (event) => {
    if (event.target === speedSelect) {
      return;
    }
    if (event.key === " ") {
      event.preventDefault();
      playButton.click();
    } else if (event.key === "ArrowRight" || event.key === "ArrowLeft") {
      event.preventDefault();
      setPlaying(false);
      const delta = (event.key === "ArrowRight" ? 1 : -1) * (event.shiftKey ? 10 : 1);
      index = Math.max(0, Math.min(count - 1, index + delta));
      slider.value = String(index);
      draw(index);
    }
  });
  setPlaying(playing);
  draw(0);
  window.setInterval(tick, 30);
})();
