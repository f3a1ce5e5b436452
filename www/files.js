// Files and links: opening scenes (JSON), ROS maps (YAML + PGM) and Moving AI
// maps by picker or drag-and-drop; JSON / CSV / PNG downloads; the copy-link
// message. Every failure is a readable message and leaves the scene as it was.

const $ = (id) => document.getElementById(id);
const text = (e) => (e && e.message ? e.message : String(e));

export function createFiles({ S, avi, message, guard, afterLoad, openLesson }) {
  async function busy(fn, heavy) {
    if (!heavy) return fn();
    $('busy').hidden = false;
    await new Promise((r) => requestAnimationFrame(() => setTimeout(r, 0)));
    try { return fn(); } finally { $('busy').hidden = true; }
  }

  async function openFiles(files) {
    files = [...files];
    if (!files.length) return;
    const lower = (f) => f.name.toLowerCase();
    const yaml = files.find((f) => /\.ya?ml$/.test(lower(f)));
    const map = files.find((f) => lower(f).endsWith('.map'));
    const json = files.find((f) => lower(f).endsWith('.json'));
    // A lesson exported from the page (TITLE.lesson.json) opens as a lesson.
    if (json && lower(json).endsWith('.lesson.json') && openLesson) return openLesson(json);
    const heavy = files.some((f) => f.size > 200_000);
    try {
      if (yaml) {
        const yamlText = await yaml.text();
        const m = /^\s*image\s*:\s*["']?([^"'\n#]+?)["']?\s*(#.*)?$/m.exec(yamlText);
        const want = m ? m[1].trim().split('/').pop() : null;
        const img = files.find((f) => f.name === want) || files.find((f) => lower(f).endsWith('.pgm'));
        if (!img) throw new Error(`${yaml.name}: also choose or drop its image${want ? ` (${want})` : ''} together with the .yaml`);
        const bytes = new Uint8Array(await img.arrayBuffer());
        const sum = await busy(() => S.pg.load_ros_map(yamlText, yaml.name, bytes, $('unknown-free').checked), heavy);
        afterLoad();
        const unknown = sum.unknown ? ` ${sum.unknown} unknown cells count as ${sum.unknown_as_free ? 'free' : 'blocked (tick "unknown = free" and open it again to change that)'}.` : '';
        const yaw = sum.yaw ? ` Its origin yaw (${sum.yaw} rad) is not applied: the map is drawn axis-aligned.` : '';
        message(`Opened the ROS map ${yaml.name} (${S.info.map.width} × ${S.info.map.height} cells).${unknown}${yaw} Place robots and goals on it.`, 'ok');
      } else if (map) {
        const t = await map.text();
        await busy(() => S.pg.load_movingai(t, map.name, 0.05), heavy);
        afterLoad();
        message(`Opened the Moving AI map ${map.name} at 0.05 m per cell.`, 'ok');
      } else if (json) {
        const t = await json.text();
        try {
          await busy(() => S.pg.load_json(t), heavy);
        } catch (e) {
          if (e instanceof WebAssembly.RuntimeError) throw e; // a trap: the panic overlay, not a file message
          throw new Error(`${json.name}: ${text(e)}. The current scene is kept.`);
        }
        afterLoad();
        message(`Opened ${json.name}.`, 'ok');
      } else {
        throw new Error(`${files.map((f) => f.name).join(', ')}: not a scene (.json), a ROS map (.yaml + .pgm) or a Moving AI map (.map)`);
      }
    } catch (e) {
      guard(e);
    }
  }

  function download(name, blob) {
    const a = document.createElement('a');
    a.href = URL.createObjectURL(blob);
    a.download = name;
    document.body.append(a);
    a.click();
    setTimeout(() => { URL.revokeObjectURL(a.href); a.remove(); }, 1000);
  }

  const safeName = () => (S.info.name || 'scene').replace(/[^\w.-]+/g, '_');

  function linkUrl() {
    return `${location.origin}${location.pathname}#${S.pg.link()}`;
  }

  async function copyLink() {
    const url = linkUrl();
    const input = document.createElement('input');
    input.readOnly = true;
    input.id = 'link-out';
    input.value = url;
    input.addEventListener('focus', () => input.select());
    let copied = false;
    try {
      await navigator.clipboard.writeText(url);
      copied = true;
    } catch (_) { /* no clipboard permission: the field below lets the user copy */ }
    const long = url.length > avi.Playground.comfortable_link_chars();
    const note = long
      ? `The link is ${url.length} characters: too long to share reliably (big map). Use Export JSON instead.`
      : `${copied ? 'Link copied' : 'Copy this link'} (${url.length} characters): it opens this scene and replays the same run.`;
    const extra = document.createElement('div');
    extra.append(input);
    if (long) {
      const b = document.createElement('button');
      b.textContent = 'Export JSON instead';
      b.addEventListener('click', () => $('export-json').click());
      extra.append(b);
    }
    message(note, long ? 'error' : 'ok', extra);
  }

  return { openFiles, download, safeName, linkUrl, copyLink };
}
