// Lessons on the page, in real headless Chromium at 1280x720: the lesson bar
// and its navigation (a screenshot of every step), every bundled task
// failing as its step opens and passing once done (the task's own solution,
// played on the page and checked in Rust from the page's runs), links to a
// step, the presenter view's large text, a lesson built on the page,
// exported, shared and reopened, and bad lesson files and links.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { useBrowser, open, shot, worldToPage, ROOT, autosaved } from './harness.mjs';

const env = useBrowser(before, after);
const HD = { viewport: { width: 1280, height: 720 } };
const LESSONS = ['paper', 'grid'].map((name) => [name, JSON.parse(fs.readFileSync(path.join(ROOT, 'lessons', `${name}.json`), 'utf8'))]);

const bar = (page) => page.evaluate(() => window.__avi.lessons.reply().bar);
const sceneJson = (page) => page.evaluate(() => window.__avi.pg.to_json());

/** Plays the run on screen to its end and waits until the lesson has recorded `runs` runs. */
async function playOut(page, runs) {
  await page.evaluate(() => { window.__avi.pause(); window.__avi.stepN(1e6); });
  await page.waitForFunction((n) => window.__avi.lessons.reply().bar.task.runs === n, runs, { timeout: 20000 });
}

test('the lesson bar: open from the menu, step k of n, next and back, close; a screenshot of every step', async () => {
  const ctx = await env.browser.newContext(HD);
  const { page, errors } = await open(ctx, env.server.url);
  const menu = await page.locator('#lesson-menu option').allTextContents();
  assert.deepEqual(menu.slice(1), LESSONS.map(([, l]) => `${l.title} (${l.steps.length} steps)`), 'titles from Rust');
  assert.equal(await page.isHidden('#lesson-bar'), true);
  for (const [name, file] of LESSONS) {
    await page.selectOption('#lesson-menu', name);
    assert.equal(await page.isVisible('#lesson-bar'), true);
    assert.equal(await page.textContent('#lesson-title'), file.title);
    for (let k = 0; k < file.steps.length; k++) {
      const step = file.steps[k];
      assert.equal(await page.textContent('#lesson-progress'), `step ${k + 1} of ${file.steps.length}`);
      assert.equal(await page.textContent('#lesson-step-title'), step.title);
      assert.equal(await page.isDisabled('#lesson-back'), k === 0);
      assert.equal(await page.isDisabled('#lesson-next'), k === file.steps.length - 1);
      assert.equal(await page.isVisible('#lesson-task'), !!step.task);
      if (step.scene.preset) assert.equal(await page.evaluate(() => window.__avi.S.info.preset), step.scene.preset, `${name} step ${k + 1}: its preset is on screen`);
      if (step.task) {
        assert.equal(await page.getAttribute('#lesson-check', 'data-state'), 'pending');
        assert.equal(await page.textContent('#lesson-check-state'), 'Not yet', 'the state in words, not only in colour');
        assert.equal(await page.isHidden('#lesson-reveal'), true, 'no reveal before the check passes');
      }
      // The text is the file's, shown as text (the markup's markers gone, nothing as HTML).
      const shown = await page.textContent('#lesson-text');
      const bare = (t) => t.replace(/[\s*`]/g, '');
      assert.equal(bare(shown), bare(step.text), `${name} step ${k + 1}: "${shown}"`);
      assert.equal(await page.locator('#lesson-text p').count(), step.text.split(/\n\s*\n/).filter((p) => p.trim()).length, 'a paragraph each');
      await shot(page, `lesson-${name}-step${k + 1}`);
      if (k + 1 < file.steps.length) await page.click('#lesson-next');
    }
    await page.click('#lesson-back');
    assert.equal(await page.textContent('#lesson-progress'), `step ${file.steps.length - 1} of ${file.steps.length}`);
  }
  await page.click('#lesson-close');
  assert.equal(await page.isHidden('#lesson-bar'), true);
  assert.equal(await page.evaluate(() => window.__avi.lessons.reply().bar), null);
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('every bundled task fails as its step opens and passes once done, checked in Rust on the page\'s runs', async () => {
  const ctx = await env.browser.newContext(HD);
  const { page, errors } = await open(ctx, env.server.url);
  let tasks = 0;
  for (const [name, file] of LESSONS) {
    for (let k = 0; k < file.steps.length; k++) {
      const task = file.steps[k].task;
      if (!task) continue;
      tasks++;
      const at = `${name} step ${k + 1}`;
      await page.evaluate(([n, s]) => window.__avi.lessons.open(n, s), [name, k]);
      let b = await bar(page);
      assert.equal(b.check_state, 'pending', `${at}: a task, not a statement`);
      // The scene as it opens, played to its end: the check still fails.
      const runs = await page.evaluate(() => window.__avi.pg.run_count());
      await playOut(page, runs);
      b = await bar(page);
      assert.equal(b.check_state, 'pending', `${at}: passes with nothing done`);
      assert.ok(b.task.missing, `${at}: says what is missing`);
      assert.match(await page.textContent('#lesson-live'), /^Check not passed yet: .+ At \d+\.\d s, /, 'the verdict and the scene in words');
      // The task done as its solution says, run by run, each played on the page.
      let done = runs;
      for (let j = 0; j < task.solution.length; j++) {
        await page.evaluate((r) => window.__avi.lessons.solution(r), j);
        done += await page.evaluate(() => window.__avi.pg.run_count());
        await playOut(page, done);
      }
      b = await bar(page);
      assert.equal(b.check_state, 'passed', `${at}: ${b.task.missing}`);
      assert.equal(await page.getAttribute('#lesson-check', 'data-state'), 'passed');
      assert.equal(await page.textContent('#lesson-check-state'), 'Passed ✓');
      assert.equal(await page.isVisible('#lesson-reveal'), true, `${at}: the reveal once it passes`);
      const live = await page.textContent('#lesson-live');
      assert.ok(live.startsWith(`Check passed: ${b.task.check}. At `), live);
      assert.equal(live.slice(`Check passed: ${b.task.check}. `.length), await page.evaluate(() => window.__avi.pg.describe()));
      const color = await page.$eval('#lesson-check', (el) => getComputedStyle(el).backgroundColor);
      assert.equal(color, 'rgb(233, 246, 238)', 'green');
      await shot(page, `lesson-${name}-step${k + 1}-passed`);
    }
  }
  assert.equal(tasks, 8);
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('a student does tasks with the page\'s own controls; a run that breaks a condition does not count', async () => {
  const ctx = await env.browser.newContext(HD);
  const { page, errors } = await open(ctx, env.server.url);
  // The size of the zone (paper, step 3): the parameter panel, then play.
  await page.selectOption('#lesson-menu', 'paper');
  await page.click('#lesson-next');
  await page.click('#lesson-next');
  assert.equal(await page.textContent('#lesson-progress'), 'step 3 of 8');
  await page.fill('#param-security_zone', '0.5');
  await page.press('#param-security_zone', 'Enter');
  await playOut(page, 1);
  assert.equal((await bar(page)).check_state, 'passed', (await bar(page)).task.missing);
  // Adaptive against conventional (step 4): compare mode runs both at once.
  await page.click('#lesson-next');
  await page.click('#compare-toggle');
  assert.deepEqual(await page.evaluate(() => window.__avi.pg.compare_pair()), ['conventional', 'adaptive']);
  await playOut(page, 2);
  assert.equal((await bar(page)).check_state, 'passed', (await bar(page)).task.missing);
  // The inflated margin (grid, step 3) keeps the map as it opened: a wall painted anywhere voids the run.
  await page.selectOption('#lesson-menu', 'grid');
  await page.click('#lesson-next');
  await page.click('#lesson-next');
  await page.fill('#param-inflation_margin', '0.3');
  await page.press('#param-inflation_margin', 'Enter');
  const info = await page.evaluate(() => window.__avi.S.info);
  const { width, height, resolution, origin } = info.map;
  const r = info.robots[0];
  const corners = [[1.5, 1.5], [width - 2.5, 1.5], [1.5, height - 2.5], [width - 2.5, height - 2.5]]
    .map(([i, j]) => [origin[0] + i * resolution, origin[1] + j * resolution]);
  const far = (p) => Math.min(Math.hypot(p[0] - r.start[0], p[1] - r.start[1]), Math.hypot(p[0] - r.goal[0], p[1] - r.goal[1]));
  const corner = corners.sort((a, b) => far(b) - far(a))[0];
  await page.click('[data-tool=wall]');
  const at = await worldToPage(page);
  await page.mouse.click(...(await at(...corner)));
  await playOut(page, 1);
  let b = await bar(page);
  assert.equal(b.check_state, 'pending', 'the painted map does not count');
  assert.match(b.task.missing, /^the map changed: this task keeps the map as the step opened/);
  assert.match(await page.textContent('#lesson-missing'), /Still missing: the map changed/);
  await page.click('#undo');
  await playOut(page, 2);
  b = await bar(page);
  assert.equal(b.check_state, 'passed', b.task.missing);
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('a reload keeps the lesson open (over the autosaved scene) and the lesson being built', async () => {
  const ctx = await env.browser.newContext(HD);
  const { page, errors } = await open(ctx, env.server.url);
  await page.selectOption('#lesson-menu', 'paper');
  await page.click('#lesson-next');
  await page.click('#lesson-next');
  await page.fill('#param-security_zone', '0.45');
  await page.press('#param-security_zone', 'Enter');
  await page.click('#build-box summary');
  await page.fill('#build-step-title', 'Kept');
  await page.click('#build-add');
  await autosaved(page);
  await page.reload();
  await page.waitForFunction(() => window.__avi && window.__avi.ready);
  const b = await bar(page);
  assert.deepEqual([b.lesson, b.step], [LESSONS[0][1].title, 2], 'the lesson, at its step');
  assert.equal(await page.evaluate(() => window.__avi.pg.param('security_zone')), 0.45, 'the scene as it was left');
  assert.deepEqual((await page.evaluate(() => window.__avi.lessons.reply().draft.steps)).map(([t]) => t), ['Kept']);
  // Closed, it stays closed; the draft stays.
  await page.click('#lesson-close');
  await page.reload();
  await page.waitForFunction(() => window.__avi && window.__avi.ready);
  assert.equal(await bar(page), null);
  assert.equal(await page.locator('#build-steps li').count(), 1);
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('a link opens a lesson at a step; the bar\'s link is that link; bad links keep everything', async () => {
  const ctx = await env.browser.newContext(HD);
  const { page, errors } = await open(ctx, `${env.server.url}#lesson=paper&step=3`);
  let b = await bar(page);
  assert.equal(b.step, 2);
  assert.equal(await page.textContent('#lesson-progress'), 'step 3 of 8');
  assert.equal(await page.evaluate(() => window.__avi.S.info.preset), LESSONS[0][1].steps[2].scene.preset);
  assert.equal(await page.evaluate(() => location.hash), '', 'consumed, as scene links are');
  await page.click('#lesson-link');
  assert.equal(await page.locator('#messages input').last().inputValue(), `${env.server.url}#lesson=paper&step=3`);
  // Another link while the page is open.
  await page.evaluate(() => { location.hash = 'lesson=grid&step=2'; });
  await page.waitForFunction(() => window.__avi.lessons.reply().bar.lesson !== 'The paper in eight steps');
  b = await bar(page);
  assert.deepEqual([b.lesson, b.step], [LESSONS[1][1].title, 1]);
  // Bad links: a clear message; the scene (edited) and the lesson stay.
  await page.evaluate(() => { window.__avi.pg.set_param('security_zone', 0.7); });
  const before = await sceneJson(page);
  for (const [hash, want] of [
    ['lesson=paper&step=99', 'step 99: the lesson has steps 1 to 8'],
    ['lesson=nope', 'no lesson named "nope"'],
    ['lesson=L1.AAAA', 'the lesson link is damaged'],
  ]) {
    await page.evaluate((h) => { location.hash = h; }, hash);
    await page.waitForFunction((w) => document.getElementById('messages').textContent.includes(w), want);
    const msg = await page.locator('#messages .msg.error').last().textContent();
    assert.ok(msg.startsWith(`This lesson link could not be opened: ${want}`) && msg.includes('The current scene and lesson are kept.'), msg);
    assert.equal(await sceneJson(page), before, `${hash}: the scene is kept`);
    b = await bar(page);
    assert.deepEqual([b.lesson, b.step], [LESSONS[1][1].title, 1], `${hash}: the lesson is kept`);
  }
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('the presenter view shows the lesson text large', async () => {
  const ctx = await env.browser.newContext(HD);
  const { page, errors } = await open(ctx, `${env.server.url}?present#lesson=paper&step=3`);
  assert.equal(await page.evaluate(() => document.body.classList.contains('presenting')), true);
  assert.equal(await page.isVisible('#lesson-bar'), true);
  assert.equal(await page.isVisible('#lesson-text'), true);
  const size = await page.$eval('#lesson-text', (el) => parseFloat(getComputedStyle(el).fontSize));
  assert.ok(size >= 20, `text at ${size}px`);
  await shot(page, 'lesson-presenter');
  await page.keyboard.press('p');
  const normal = await page.$eval('#lesson-text', (el) => parseFloat(getComputedStyle(el).fontSize));
  assert.ok(normal < size, `${normal}px outside the presenter view`);
  assert.deepEqual(errors, []);
  await ctx.close();
});

async function download(page, id) {
  const [d] = await Promise.all([page.waitForEvent('download'), page.click(id)]);
  const chunks = [];
  for await (const c of await d.createReadStream()) chunks.push(c);
  return { name: d.suggestedFilename(), text: Buffer.concat(chunks).toString() };
}

test('a teacher builds a lesson on the page, exports it and shares it; both reopen to the same lesson', async () => {
  const ctx = await env.browser.newContext(HD);
  const { page, errors } = await open(ctx, env.server.url);
  await page.click('#build-box summary');
  const kinds = await page.locator('#build-check option').evaluateAll((os) => os.map((o) => o.value));
  assert.deepEqual(kinds.slice(1), await page.evaluate(() => window.__avi.avi.lesson_catalog().checks.map((c) => c.kind)), 'the check kinds from Rust');
  assert.ok(!kinds.includes('all'));
  await page.fill('#build-title', 'Zones, my way');
  await page.press('#build-title', 'Tab');
  // Step 1: the preset as it is, text only.
  await page.selectOption('#preset', 'paper-sim1');
  await page.fill('#build-step-title', 'Meet the robot');
  await page.fill('#build-text', 'The robot follows its *path*.\n\nIt sees the box with **seven** rays: <b>not bold</b>.');
  await page.click('#build-add');
  // Step 2: an edited scene, with a task the student has to do.
  await page.evaluate(() => window.__avi.pg.set_param('security_zone', 0.6));
  await page.fill('#build-step-title', 'A smaller zone');
  await page.fill('#build-text', 'The zone is 0.6 m now.');
  await page.selectOption('#build-check', 'cross_track_under');
  await page.fill('[data-field=max_m]', '0.05');
  await page.fill('#build-task-text', 'Move the box off the path, then play.');
  await page.check('#build-keep input[value=robots]');
  await page.fill('#build-reveal', 'No box, no detour.');
  await page.click('#build-add');
  // Step 3: a check that already holds is kept, and said to be a statement.
  await page.selectOption('#preset', 'paper-sim1');
  await page.fill('#build-step-title', 'It arrives');
  await page.selectOption('#build-check', 'arrives');
  await page.click('#build-add');
  assert.match(await page.textContent('#messages'), /Step 3: its check already holds as the step opens, so it is shown as a statement/);
  assert.equal(await page.locator('#build-steps li').count(), 3);
  await shot(page, 'lesson-builder');

  const file = await download(page, '#build-export');
  assert.equal(file.name, 'Zones_my_way.lesson.json');
  const json = JSON.parse(file.text);
  assert.equal(json.title, 'Zones, my way');
  assert.deepEqual(json.steps.map((s) => s.title), ['Meet the robot', 'A smaller zone', 'It arrives']);
  assert.deepEqual(json.steps[0].scene, { preset: 'paper-sim1' });
  assert.equal(json.steps[1].scene.inline.params.security_zone, 0.6);
  assert.deepEqual(json.steps[1].task.check, { kind: 'cross_track_under', robot: 0, max_m: 0.05 });
  assert.deepEqual(json.steps[1].task.given, [{ kind: 'unchanged', part: 'robots' }]);

  await page.click('#build-share');
  const shared = await page.locator('#messages input').last().inputValue();
  assert.ok(shared.startsWith(`${env.server.url}#lesson=L1.`) && shared.endsWith('&step=1'), shared);

  // Reopened from the file in a fresh page: the same lesson (its link, which carries it whole, is the shared one).
  const other = await env.browser.newContext(HD);
  const { page: p2, errors: e2 } = await open(other, env.server.url);
  await p2.setInputFiles('#lesson-file', { name: file.name, mimeType: 'application/json', buffer: Buffer.from(file.text) });
  await p2.waitForFunction(() => window.__avi.lessons.reply().bar);
  let b = await bar(p2);
  assert.deepEqual([b.lesson, b.of, b.title], ['Zones, my way', 3, 'Meet the robot']);
  assert.equal(`${env.server.url}#${b.link}`, shared);
  // The text is text: the tag is shown as typed, the markup made elements.
  assert.equal(await p2.locator('#lesson-text p').count(), 2);
  assert.equal(await p2.textContent('#lesson-text strong'), 'seven');
  assert.equal(await p2.textContent('#lesson-text em'), 'path');
  assert.equal(await p2.locator('#lesson-text b').count(), 0);
  assert.ok((await p2.textContent('#lesson-text')).includes('<b>not bold</b>'));
  await p2.click('#lesson-next');
  assert.equal(await p2.evaluate(() => window.__avi.pg.param('security_zone')), 0.6, 'the edited scene');
  assert.equal(await p2.getAttribute('#lesson-check', 'data-state'), 'pending');
  await p2.click('#lesson-next');
  assert.equal(await p2.getAttribute('#lesson-check', 'data-state'), 'statement');
  assert.equal(await p2.textContent('#lesson-check-state'), 'Statement');
  // Dropped on the canvas, the exported file opens as a lesson too (not as a scene).
  await p2.evaluate(() => window.__avi.lessons.command({ op: 'close' }));
  await p2.evaluate((t) => window.__avi.openFiles([new File([t], 'Zones_my_way.lesson.json', { type: 'application/json' })]), file.text);
  await p2.waitForFunction(() => window.__avi.lessons.reply().bar);
  assert.equal((await bar(p2)).lesson, 'Zones, my way');
  // Reopened from the shared link in a third page: the same lesson.
  const third = await env.browser.newContext(HD);
  const { page: p3, errors: e3 } = await open(third, shared);
  b = await bar(p3);
  assert.deepEqual([b.lesson, b.of, b.step], ['Zones, my way', 3, 0]);
  assert.equal(`${env.server.url}#${b.link}`, shared);
  assert.deepEqual([errors, e2, e3], [[], [], []]);
  await Promise.all([ctx.close(), other.close(), third.close()]);
});

test('a bad lesson file gets a message naming what is wrong, and nothing is lost', async () => {
  const ctx = await env.browser.newContext(HD);
  const { page, errors } = await open(ctx, `${env.server.url}#lesson=paper&step=2`);
  await page.evaluate(() => window.__avi.pg.set_param('security_zone', 0.7));
  const before = await sceneJson(page);
  const files = [
    ['v2.json', '{"lesson": 2, "title": "t", "steps": []}', 'v2.json: this file is not a valid lesson: lesson: version 2 is not supported (this build reads 1).'],
    ['robot.json', JSON.stringify({ lesson: 1, title: 't', steps: [{ title: 'a', scene: { preset: 'paper-sim1' }, text: 'x', task: { text: 'y', check: { kind: 'arrives', robot: 3 }, reveal: 'z' } }] }),
      'robot.json: this file is not a valid lesson: steps[0].task.check.robot: 3, but the scene has 1 robot.'],
    ['text.json', 'not json', 'text.json: this file is not a valid lesson: '],
  ];
  for (const [name, body, want] of files) {
    await page.setInputFiles('#lesson-file', { name, mimeType: 'application/json', buffer: Buffer.from(body) });
    await page.waitForFunction((n) => document.getElementById('messages').textContent.includes(n), name);
    const msg = await page.locator('#messages .msg.error').last().textContent();
    assert.ok(msg.startsWith(want) && msg.includes('The current scene and lesson are kept.'), msg);
    assert.equal(await sceneJson(page), before);
    assert.equal((await bar(page)).step, 1);
  }
  assert.deepEqual(errors, []);
  await ctx.close();
});
