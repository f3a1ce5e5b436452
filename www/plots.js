// The live plots of one robot's telemetry, and their export. Rust builds each
// plot (src/view/plots.rs: its name, title, series, columns, colours, axes and
// compare mode's two runs) and draws it; this file makes a canvas per plot,
// says when to draw, and wires the export buttons: SVG (the plot's frame
// written by Rust) and PNG (the same frame drawn at 2x on a canvas).

export function createPlots(S, avi, section, api) {
  const plots = avi.plot_list().map(([name, title]) => {
    const box = document.createElement('div');
    box.className = 'plot';
    const canvas = document.createElement('canvas');
    canvas.dataset.plot = name;
    canvas.setAttribute('role', 'img');
    canvas.setAttribute('aria-label', `${title} plot`);
    const bar = document.createElement('div');
    bar.className = 'plot-export';
    for (const kind of ['SVG', 'PNG']) {
      const b = document.createElement('button');
      b.type = 'button';
      b.textContent = kind;
      b.dataset.export = kind.toLowerCase();
      b.title = `Download the ${title} plot as ${kind}`;
      b.setAttribute('aria-label', b.title);
      b.addEventListener('click', () => exportPlot(plot, kind));
      bar.append(b);
    }
    box.append(canvas, bar);
    section.append(box);
    const plot = { name, title, canvas };
    return plot;
  });

  // The plotted robot, if there is one (the selected robot, else robot 0).
  const robot = () => {
    const r = S.plotRobot();
    return r >= 0 && r < S.pg.robot_count() ? r : undefined;
  };
  // What to ask Rust for: plot `name` of the plotted robot, laid out at the canvas's CSS size, `dpr`
  // device px each. S.plotScale (the presenter view's) draws text and lines larger: the plot is laid
  // out that much smaller, scaled up.
  const request = (name, canvas, dpr) => {
    const z = S.plotScale || 1;
    return { plot: name, robot: robot(), width: (canvas.clientWidth || 300) / z, height: (canvas.clientHeight || 110) / z, dpr: dpr * z };
  };

  function draw() {
    for (const { name, canvas } of plots) S.pg.draw_plot(canvas, request(name, canvas, window.devicePixelRatio || 1));
  }

  // The file name: the scene, the plot, the robot and the scene time.
  const fileName = (name, ext) => {
    const r = robot();
    return `${api.safeName()}-${name}-${r === undefined ? 'no-robot' : `robot${r}`}-t${S.pg.time().toFixed(2)}s.${ext}`;
  };

  function exportPlot({ name, canvas }, kind) {
    try {
      if (kind === 'SVG') {
        const svg = S.pg.plot_svg(canvas, request(name, canvas, 1));
        api.download(fileName(name, 'svg'), new Blob([svg], { type: 'image/svg+xml' }));
        return;
      }
      // The canvas at 2x: twice its CSS size, as it shows (the presenter view's larger text included).
      const off = document.createElement('canvas');
      S.pg.draw_plot(off, request(name, canvas, 2));
      const file = fileName(name, 'png');
      off.toBlob((blob) => (blob ? api.download(file, blob) : api.guard(new Error(`${file}: the browser could not make the PNG`))), 'image/png');
    } catch (e) {
      api.guard(e);
    }
  }

  return { draw, canvases: () => plots.map((p) => p.canvas) };
}
