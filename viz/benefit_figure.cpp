#include "viz/benefit_figure.h"

#include "render/line_chart.h"
#include "viz/evaluation_figures.h"

namespace viz {
cv::Mat benefitFigure(const pipeline::BenefitResult& r) {
  struct Metric {
    const char* title;
    augment::Interval pipeline::BenefitCell::*field;
  };
  const Metric metrics[] = {{"balanced accuracy", &pipeline::BenefitCell::balanced_accuracy},
                            {"AUC", &pipeline::BenefitCell::auc},
                            {"accuracy", &pipeline::BenefitCell::accuracy}};
  std::vector<render::LinePanel> panels;
  for (const Metric& m : metrics) {
    render::LinePanel panel;
    panel.title = m.title;
    panel.y_floor = 0;
    panel.y_ceiling = 1;
    for (const std::string& method : r.options.methods) {
      render::LineSeries s;
      s.name = method;
      s.color = methodColor(method);
      for (const pipeline::BenefitCell& c : r.cells) {
        if (c.method != method) continue;
        const augment::Interval& i = c.*m.field;
        s.x.push_back(c.originals);
        s.y.push_back(i.value);
        s.lo.push_back(i.lo);
        s.hi.push_back(i.hi);
      }
      panel.series.push_back(std::move(s));
    }
    panels.push_back(std::move(panel));
  }
  const std::string title = "is_close classifier on " + std::to_string(r.test) +
                            " held-out transitions (" + r.scene_name +
                            "), mean and 95% interval over " + std::to_string(r.options.seeds) +
                            " seeds, K = " + std::to_string(r.options.augmentations);
  return render::drawLineCharts(title, panels, "original transitions N (log scale)");
}

}  // namespace viz
