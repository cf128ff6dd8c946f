// A plotly chart that stays on the page across Streamlit reruns (ui/charts.py).
//
// Streamlit calls this function when the element is first drawn and again whenever its data
// changes; `parentElement` is the same element each time, so the chart's div is made once and
// updated with Plotly.react, which redraws only what changed (a 3-D scene keeps its WebGL
// context) and replaces the animation's frames.
// data = {figure: JSON text of {data, layout, frames}, config: plotly config, plotly: plotly.js's url}.
function loadPlotly(url) {
  if (!window.__walkfitPlotly) {
    window.__walkfitPlotly = window.Plotly ? Promise.resolve(window.Plotly) : new Promise((resolve, reject) => {
      const script = document.createElement("script");
      script.src = url;
      script.onload = () => resolve(window.Plotly);
      script.onerror = () => { window.__walkfitPlotly = null; reject(new Error("cannot load " + url)); };
      document.head.appendChild(script);
    });
  }
  return window.__walkfitPlotly;
}

export default function (component) {
  const { data, parentElement } = component;
  let div = parentElement.querySelector(":scope > .walkfit-chart");
  if (!div) {
    div = document.createElement("div");
    div.className = "walkfit-chart";
    div.style.width = "100%";
    parentElement.appendChild(div);
    // follow the column's width (a hidden chart, e.g. in a closed tab, has none to follow)
    new ResizeObserver(() => {
      if (window.Plotly && div._fullLayout && div.offsetWidth > 0 && div.offsetHeight > 0) {
        window.Plotly.Plots.resize(div).catch(() => {});
      }
    }).observe(div);
  }
  const figure = JSON.parse(data.figure);
  div._walkfitLatest = figure;
  // updates are drawn one after the other; one that a newer one overtook is skipped
  div._walkfitQueue = (div._walkfitQueue || Promise.resolve())
    .then(() => loadPlotly(data.plotly))
    .then(Plotly => (div._walkfitLatest === figure
      ? Plotly.react(div, {...figure, config: data.config}) : null))
    .catch(error => { div.textContent = "The chart could not be drawn: " + error; });
}
