// The timeline under the canvas: a slider over the run so far (both runs in
// compare mode). Dragging it back shows the scene at that moment, exactly as
// it was (the handle restores a snapshot and re-simulates); play continues
// from there. The buttons and the ← / → keys step back and forward one step.

const $ = (id) => document.getElementById(id);

export function createTimeline(S, api) {
  const range = $('tl-range'), out = $('tl-time');
  let shown = { at: -1, end: -1 };

  // The slider follows the run (cheap: only when the step count moved).
  function update() {
    const pg = S.pg;
    const at = pg.steps(), end = pg.furthest_steps();
    if (at === shown.at && end === shown.end) return;
    shown = { at, end };
    range.max = String(end);
    range.value = String(at);
    const dt = pg.dt();
    out.textContent = at < end ? `${(at * dt).toFixed(2)} s of ${(end * dt).toFixed(2)} s` : `${(at * dt).toFixed(2)} s`;
    out.classList.toggle('back', at < end);
    range.setAttribute('aria-valuetext', out.textContent);
  }

  // Shows step `n` (0 … the furthest reached); pauses the run.
  function seek(n) {
    api.pause();
    try { S.pg.seek(n); } catch (e) { api.guard(e); return; }
    api.shown();
    update();
  }

  function back() {
    if (S.pg.steps() > 0) seek(S.pg.steps() - 1);
  }

  // Forward within the run so far, or one new step at its end.
  function forward() {
    if (S.pg.steps() < S.pg.furthest_steps()) seek(S.pg.steps() + 1);
    else { api.pause(); S.pg.step(1); api.shown(); update(); }
  }

  range.addEventListener('input', () => seek(Number(range.value)));
  $('tl-back').addEventListener('click', back);
  $('tl-fwd').addEventListener('click', forward);

  return { update, back, forward, seek };
}
