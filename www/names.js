// The names, colours and legend lines the core defines (src/view/names.rs):
// the page builds its menus and its legend from them and spells none itself.

const $ = (id) => document.getElementById(id);

// Reads the vocabulary once: the swatches' colours become CSS custom
// properties, the controller menus are filled. Returns it, with `label(name)`.
export function loadVocabulary(avi) {
  const V = avi.vocabulary();
  const root = document.documentElement.style;
  for (const [name, color] of V.css_colors) root.setProperty(`--${name}`, color);
  const labels = new Map(V.controllers.map((c) => [c.name, c]));
  V.label = (name) => labels.get(name)?.label ?? name;
  V.short = (name) => labels.get(name)?.short ?? name;
  const fill = (sel, chosen) => {
    for (const c of V.controllers) sel.add(new Option(c.label, c.name, false, c.name === chosen));
  };
  fill($('controller'), V.controllers[0].name);
  fill($('compare-a'), V.compare_default[0]);
  fill($('compare-b'), V.compare_default[1]);
  for (const [id, list] of [['scan', V.scans], ['planner', V.planners]]) {
    for (const c of list) $(id).add(new Option(c.label, c.name));
  }
  return V;
}

// On a phone the legend folds to its button; a tap opens or folds it.
export function attachLegendToggle() {
  const b = $('legend-toggle');
  b.addEventListener('click', () => {
    const open = $('legend').classList.toggle('open');
    b.setAttribute('aria-expanded', String(open));
    b.textContent = open ? 'Legend ▾' : 'Legend';
  });
}

// The legend's lines before the layer badges, with the scene's numbers
// (`pg.legend()`): rebuilt when they change.
export function updateLegend(pg) {
  const lines = pg.legend();
  const box = $('legend');
  const key = JSON.stringify(lines);
  if (box.dataset.lines === key) return;
  box.dataset.lines = key;
  for (const old of box.querySelectorAll('[data-legend]')) old.remove();
  const before = $('legend-layer');
  for (const { swatch, label } of lines) {
    const span = document.createElement('span');
    span.dataset.legend = swatch;
    span.id = `legend-${swatch}`;
    const i = document.createElement('i');
    i.className = `sw ${swatch}`;
    span.append(i, label);
    box.insertBefore(span, before);
  }
}
