"""Debian's chromium, headless at the Pi's 800 x 480, driven by selenium: the panel's tests and benchmark.

Nothing is downloaded: the browser and its driver are the system's (``apt-get install chromium
chromium-driver``; ``make test`` does it), so Selenium Manager is never asked for one.
"""
from pathlib import Path

__all__ = ['CHROMIUM', 'CHROMEDRIVER', 'available', 'open_browser']

CHROMIUM, CHROMEDRIVER = Path('/usr/bin/chromium'), Path('/usr/bin/chromedriver')
WIDTH, HEIGHT = 800, 480


def available():
    """True when both the browser and its driver are installed."""
    return CHROMIUM.exists() and CHROMEDRIVER.exists()


def open_browser(url):
    """A headless chromium showing ``url`` at 800 x 480, with its console and network logs kept."""
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = str(CHROMIUM)
    # No background traffic of the browser's own: every request the tests see comes from the page.
    for argument in ('--headless=new', '--no-sandbox', '--disable-dev-shm-usage', f'--window-size={WIDTH},{HEIGHT}',
                     '--disable-gpu', '--no-first-run', '--disable-background-networking',
                     '--disable-component-update', '--disable-sync', '--disable-default-apps'):
        options.add_argument(argument)
    options.set_capability('goog:loggingPrefs', {'browser': 'ALL', 'performance': 'ALL'})
    driver = webdriver.Chrome(options=options, service=Service(str(CHROMEDRIVER)))
    driver.execute_cdp_cmd('Emulation.setDeviceMetricsOverride',
                           {'width': WIDTH, 'height': HEIGHT, 'deviceScaleFactor': 1, 'mobile': False})
    driver.get(url)
    return driver
