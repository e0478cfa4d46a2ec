// The playground in headless Chromium (Debian's chromium, driven by
// playwright-core) against a live motiond: the page loads with no console
// error, Generate renders a canvas that changes between frames, and a dropped
// Vicon CSV and the same trial as C3D are classified with the same labels shown.
//   MOTION_HTTP=http://127.0.0.1:PORT MOTION_TRIAL=trial.csv MOTION_TRIAL_C3D=trial.c3d \
//     node --test tests/playground.test.mjs
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { chromium } from 'playwright-core';

const base = process.env.MOTION_HTTP;
const trial = process.env.MOTION_TRIAL;
const trialC3d = process.env.MOTION_TRIAL_C3D;

test('generate plays and a dropped trial is classified', async () => {
  const browser = await chromium.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    args: ['--no-sandbox', '--disable-gpu', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-quic',
           '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  try {
    const page = await browser.newPage({ viewport: { width: 1000, height: 700 } });
    const problems = [];
    page.on('console', (m) => { if (m.type() === 'error') problems.push(m.text()); });
    page.on('pageerror', (e) => problems.push(String(e)));
    await page.goto(base + '/');
    await page.waitForSelector('body[data-ready="true"]', { timeout: 30000 });

    await page.selectOption('#weight', 'heaviest');
    await page.fill('#count', '2');
    await page.click('#generate');
    await page.waitForSelector('body[data-generated="2"], #status.error', { timeout: 60000 });
    assert.equal(await page.getAttribute('body', 'data-generated'), '2', await page.textContent('#status'));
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
  } finally {
    await browser.close();
  }
});
