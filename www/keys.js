// The canvas from the keyboard (src/view/keys.rs decides): with the canvas
// focused, Tab and Shift+Tab step through the handles (each robot's start,
// heading and goal, then the route points), the arrow keys move the focused
// one by a cell (Shift: five; a heading turns), Enter opens the selection's
// fields, Escape lets go. Past the last handle Tab leaves the canvas as usual.
// Each step is said in the canvas's live description.

const ARROWS = { ArrowLeft: [-1, 0], ArrowRight: [1, 0], ArrowUp: [0, 1], ArrowDown: [0, -1] };

export function attachKeys(canvas, S, api) {
  const say = (text) => { document.getElementById('view-desc').textContent = text; };
  canvas.addEventListener('keydown', (e) => {
    if (e.ctrlKey || e.metaKey || e.altKey) return;
    if (e.key === 'Tab') {
      const said = S.pg.key_focus(!e.shiftKey);
      api.refreshSelection();
      if (said === undefined || said === null) return; // past the end: the browser moves the focus on
      e.preventDefault();
      say(said);
    } else if (ARROWS[e.key] && S.pg.has_key_handle()) {
      e.preventDefault();
      e.stopPropagation(); // not the timeline's step keys
      const [dx, dy] = ARROWS[e.key];
      const said = api.act(() => S.pg.key_move(dx, dy, e.shiftKey)); // a refused move says why
      if (said) say(said);
    } else if (e.key === 'Enter' && S.pg.has_key_handle()) {
      e.preventDefault();
      e.stopPropagation();
      const first = document.querySelector('#sel-body input, #sel-body select');
      if (first) first.focus();
    } else if (e.key === 'Escape' && S.pg.has_key_handle()) {
      e.stopPropagation();
      S.pg.key_release();
      api.select(null);
      say('Let go: Tab to a handle again, or on to the next control.');
    }
  });
  canvas.addEventListener('blur', () => { S.pg.key_release(); });
}
