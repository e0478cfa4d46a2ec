// The playground in headless Chromium (Debian's chromium, driven by
// playwright-core) against a live motiond: the page loads with no console
// error, Generate renders a canvas that changes between frames, and a dropped
// Vicon CSV and the same trial as C3D are classified with the same labels shown;
// the model version choice lists the generator's labels from /v1/models, and the
// served default with a destination and a size carries the bowl to the
// destination (its two tables drawn); the version labelled "previous", which
// knows no scene, offers no destination.
//   MOTION_HTTP=http://127.0.0.1:PORT MOTION_TRIAL=trial.csv MOTION_TRIAL_C3D=trial.c3d \
//     node --test tests/playground.test.mjs
// MOTION_PLAYGROUND_DIR=DIR: the page's own files (/, /static/playground.js,
// /static/vicon_csv.js) from DIR instead of the ones built into motiond (three.js
// and the API still from motiond), to test an edited playground without a rebuild.
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { after, before, test } from 'node:test';
import { chromium } from 'playwright-core';

const base = process.env.MOTION_HTTP;
const trial = process.env.MOTION_TRIAL;
const trialC3d = process.env.MOTION_TRIAL_C3D;
const sourceDir = process.env.MOTION_PLAYGROUND_DIR;
// The destination asked of the served default; MOTION_EXPECT_BOWL_END="x,y" expects another end (to
// see the check fail).
const TO = { x: 1.5, y: 0.8, startHeight: 0.7, endHeight: 0.9 };
const EXPECT = (process.env.MOTION_EXPECT_BOWL_END || `${TO.x},${TO.y}`).split(',').map(Number);

let browser;
before(async () => {
  browser = await chromium.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    args: ['--no-sandbox', '--disable-gpu', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-quic',
           '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
});
after(async () => {
  await browser?.close();
});

// A page on the playground, ready, with its console errors collected in problems.
async function openPlayground() {
  const page = await browser.newPage({ viewport: { width: 1000, height: 700 } });
  const problems = [];
  page.on('console', (m) => { if (m.type() === 'error') problems.push(m.text()); });
  page.on('pageerror', (e) => problems.push(String(e)));
  if (sourceDir) {
    const own = { '/': ['index.html', 'text/html'], '/static/playground.js': ['playground.js', 'text/javascript'],
                  '/static/vicon_csv.js': ['vicon_csv.js', 'text/javascript'] };
    await page.route((url) => url.origin === new URL(base).origin && url.pathname in own, (route) => {
      const [file, contentType] = own[new URL(route.request().url()).pathname];
      return route.fulfill({ status: 200, contentType, body: readFileSync(join(sourceDir, file)) });
    });
  }
  await page.goto(base + '/');
  await page.waitForSelector('body[data-ready="true"][data-versions]', { timeout: 30000 });
  return { page, problems };
}

// Generate and wait for its end: the number of motions (data-generated), else the error status.
async function generate(page) {
  await page.click('#generate');
  await page.waitForSelector('body[data-generated], #status.error', { timeout: 60000 });
  return { generated: await page.getAttribute('body', 'data-generated'), status: await page.textContent('#status'),
           error: await page.$eval('#status', (s) => s.classList.contains('error')) };
}

async function setDestination(page, to) {
  await page.check('#destination');
  await page.fill('#end-x', String(to.x));
  await page.fill('#end-y', String(to.y));
  await page.fill('#start-height', String(to.startHeight));
  await page.fill('#end-height', String(to.endHeight));
}

test('generate plays and a dropped trial is classified', async () => {
  const { page, problems } = await openPlayground();
  await page.selectOption('#weight', 'heaviest');
  await page.fill('#count', '2');
  const g = await generate(page);
  assert.equal(g.generated, '2', g.status);
  const canvas = page.locator('#view3d');
  const first = await canvas.screenshot();
  await page.waitForTimeout(700);
  const later = await canvas.screenshot();
  assert.notDeepEqual(first, later, 'the canvas does not change between frames');
  const downloads = await page.$$eval('#downloads a', (as) => as.map((a) => a.textContent));
  assert.ok(downloads.some((d) => d.endsWith('.csv')), 'no CSV download: ' + downloads);

  const classify = async (path) => {
    const name = path.split('/').pop();
    await page.setInputFiles('#file', path);
    await page.waitForSelector(`body[data-classified="${name}"], #status.error`, { timeout: 60000 });
    assert.equal(await page.getAttribute('body', 'data-classified'), name, await page.textContent('#status'));
    return page.$$eval('.label', (ls) => Object.fromEntries(ls.map((l) => [l.dataset.task, l.textContent])));
  };
  const labels = await classify(trial);
  assert.deepEqual(Object.keys(labels).sort(), ['balance', 'strategy', 'weight']);
  assert.ok(['heavy', 'heavier', 'heaviest'].includes(labels.weight), JSON.stringify(labels));
  assert.deepEqual(await classify(trialC3d), labels, 'the C3D of the trial is classified otherwise');
  assert.deepEqual(problems, [], 'console errors');
  await page.close();
});

test('the served default carries the bowl to the destination; the previous version offers none', async () => {
  const { page, problems } = await openPlayground();
  assert.equal(await page.getAttribute('body', 'data-versions'), 'listed', 'the versions are not listed from /v1/models');
  assert.equal(await page.getAttribute('body', 'data-tables'), '0', 'tables drawn without a destination');
  const previous = await page.$('#version option[data-label="previous"]');
  assert.ok(previous, 'no option for the label previous: ' +
            (await page.$$eval('#version option', (os) => os.map((o) => o.textContent))));

  // The version labelled previous (10) has no size and no scene inputs: the size choice offers
  // nothing to send and the destination cannot be chosen.
  await page.selectOption('#version', await previous.getAttribute('value'));
  assert.deepEqual(await page.$$eval('#size option', (os) => os.map((o) => o.value)), ['']);
  assert.equal(await page.getAttribute('body', 'data-scene'), 'no');
  assert.ok(await page.isDisabled('#destination'), 'a destination offered to a version without scene inputs');

  // The served default, size L, to (1.5, 0.8) from a 0.7 m table to a 0.9 m one. Its sizes and its
  // trained table heights are those /v1/models lists for the default version.
  await page.selectOption('#version', '');
  await setDestination(page, TO);
  assert.equal(await page.getAttribute('body', 'data-tables'), '2', 'the destination does not draw two tables');
  const listed = await page.evaluate(async () => {
    const { models } = await (await fetch('/v1/models')).json();
    const g = models.find((m) => m.name === 'generator-cond');
    return g.versionSchemas.find((s) => String(s.version) === String(g.version));
  });
  const sizes = listed.labels.find((l) => l.name === 'size').values;
  assert.deepEqual(await page.$$eval('#size option', (os) => os.map((o) => o.value)), ['', ...sizes]);
  const startRange = listed.sceneInputs.find((r) => r.name === 'start_table_height_m');
  assert.equal(Number(await page.getAttribute('#start-height', 'min')), startRange.min);
  assert.equal(Number(await page.getAttribute('#start-height', 'max')), startRange.max);
  assert.equal(await page.getAttribute('body', 'data-scene'), 'yes');
  await page.selectOption('#size', 'L');
  const g = await generate(page);
  assert.equal(g.generated, '1', g.status);
  assert.ok(!g.error, g.status);
  assert.equal(await page.getAttribute('body', 'data-model'), `generator-cond ${listed.version}`);
  const [end] = JSON.parse(await page.getAttribute('body', 'data-bowl-ends'));
  const off = Math.hypot(end[0] - EXPECT[0], end[1] - EXPECT[1]);
  assert.ok(off <= 0.1, `the bowl ends at (${end[0]}, ${end[1]}), ${off.toFixed(3)} m from (${EXPECT})`);
  assert.equal(await page.getAttribute('body', 'data-tables'), '2');

  // A height outside the trained range: its error in the status line.
  await page.fill('#end-height', '0.3');
  const low = await generate(page);
  assert.ok(low.error, 'a 0.3 m table is accepted: ' + low.status);
  assert.match(low.status, /INVALID_ARGUMENT: placement\.end_table_height_m/);

  // On to the previous version: the destination is dropped, its tables too, and Generate is served.
  await page.selectOption('#version', await previous.getAttribute('value'));
  assert.ok(!(await page.isChecked('#destination')), 'the destination stays chosen for a version without scene');
  assert.equal(await page.getAttribute('body', 'data-tables'), '0');
  const plain = await generate(page);
  assert.equal(plain.generated, '1', plain.status);
  assert.equal(await page.getAttribute('body', 'data-model'), 'generator-cond 10');
  // Chromium logs each refused request; nothing else.
  const refusal = 'Failed to load resource: the server responded with a status of 400 (Bad Request)';
  assert.deepEqual(problems, [refusal], 'console errors');
  await page.close();
});
