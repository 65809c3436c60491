// Debian's chromium, headless, driven by puppeteer-core (from build-wasm/npm; it downloads no
// browser), for the explorer's test and benchmark. The flags keep it off the network: without
// them its background connections are refused by a closed network and slow every start.
import {mkdtempSync, rmSync} from 'node:fs';
import {createRequire} from 'node:module';
import {tmpdir} from 'node:os';
import {join, resolve} from 'node:path';
import {pathToFileURL} from 'node:url';

export async function launch(build) {
  const puppeteer = createRequire(join(resolve(build), 'npm/'))('puppeteer-core');
  const profile = mkdtempSync(join(tmpdir(), 'posicast-chromium-'));
  const browser = await puppeteer.launch({
    executablePath: '/usr/bin/chromium',
    headless: true,
    args: ['--no-sandbox', '--headless', '--disable-gpu', '--disable-quic', '--disable-background-networking',
           '--disable-component-update', '--disable-sync', '--no-first-run', `--user-data-dir=${profile}`],
  });
  return {
    browser,
    async close() {
      await browser.close();
      rmSync(profile, {recursive: true, force: true});
    },
  };
}

// The page at `file` with the query of `state` ({view, key: value}), once its module has loaded
// and its first redraw is done. Errors of the page's own scripts fail the caller.
export async function openPage(browser, file, state = {}) {
  const page = await browser.newPage();
  await page.setViewport({width: 1200, height: 900});
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  page.errors = errors;
  const url = pathToFileURL(resolve(file));
  url.search = new URLSearchParams(state).toString();
  await page.goto(url.href);
  await page.waitForSelector('body[data-ready="1"]', {timeout: 60000});
  return page;
}

// Every shown value of the page's numbers table: {path: text}.
export function shownNumbers(page) {
  return page.$$eval('#numbers td[data-testid]', (cells) => Object.fromEntries(cells.map((c) => [c.dataset.testid, c.textContent])));
}

// Types `text` into the control of `key` (replacing its value) and waits for the redraw.
export async function setControl(page, key, text) {
  const before = await page.evaluate(() => window.posicastExplorer.redraws);
  await page.$eval(`[data-testid="control-${key}"]`, (input, value) => {
    input.value = value;
    input.dispatchEvent(new Event(input.tagName === 'SELECT' ? 'change' : 'input'));
  }, text);
  await page.waitForFunction((n) => window.posicastExplorer.redraws > n, {}, before);
}

// Drops a file named `name` with `content` on the page's drop zone, as a user dragging it there,
// and waits for the redraw it starts.
export async function dropFile(page, name, content) {
  const before = await page.evaluate(() => window.posicastExplorer.redraws);
  await page.$eval('#drop', (drop, file, text) => {
    const data = new DataTransfer();
    data.items.add(new File([text], file, {type: 'text/csv'}));
    drop.dispatchEvent(new DragEvent('drop', {dataTransfer: data, bubbles: true, cancelable: true}));
  }, name, content);
  await page.waitForFunction((n) => window.posicastExplorer.redraws > n, {}, before);
}
