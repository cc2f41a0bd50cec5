//! The surface style's targets and passes (shaders/render/surface.wgsl): the scene behind the
//! fluid, the spheres' nearest depth and summed thickness, the filter's two passes and the shading,
//! all off-screen at the frame's size.

use crate::render::pipelines::{
    render_pipeline, sphere_pipeline, DepthUse, ImpostorVertex, PipelineSpec, COLOR_FORMAT,
    FLUID_STENCIL, IMPOSTOR_VERTICES,
};

const DISTANCE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Float;
const THICKNESS_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R16Float;
/// Tinted: the thickness and the thickness-weighted colour.
const TINTED_THICKNESS_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;

/// A target and the view passes draw into and read from.
struct Target {
    texture: wgpu::Texture,
    view: wgpu::TextureView,
}

fn target(
    device: &wgpu::Device,
    label: &str,
    format: wgpu::TextureFormat,
    size: (u32, u32),
) -> Target {
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width: size.0,
            height: size.1,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT
            | wgpu::TextureUsages::TEXTURE_BINDING
            | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    Target {
        view: texture.create_view(&Default::default()),
        texture,
    }
}

/// Everything the surface style adds to the renderer.
pub struct SurfacePasses {
    /// What lies behind the fluid (background and obstacles), then the fluid's own targets.
    pub scene: wgpu::TextureView,
    scene_texture: wgpu::Texture,
    distance: Target,
    thickness: Target,
    filtered: [Target; 2],
    depth_pipeline: wgpu::RenderPipeline,
    thickness_pipeline: wgpu::RenderPipeline,
    filter_pipeline: wgpu::RenderPipeline,
    shade_pipeline: wgpu::RenderPipeline,
    /// Bind groups of group 1: filter x (distance -> filtered[0]), filter y (filtered[0] ->
    /// filtered[1]), shade (filtered[1], thickness, scene).
    filter_x: wgpu::BindGroup,
    filter_y: wgpu::BindGroup,
    shade: wgpu::BindGroup,
}

impl SurfacePasses {
    /// The passes for frames of `size`; `tinted` shades the water with the colour_by colours.
    pub fn new(
        device: &wgpu::Device,
        params_layout: &wgpu::BindGroupLayout,
        size: (u32, u32),
        tinted: bool,
    ) -> Self {
        let (thickness_format, thickness_vertex, thickness_fragment, shade_fragment) =
            thickness_style(tinted);
        use wgpu::util::DeviceExt;
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("surface"),
            source: wgpu::ShaderSource::Wgsl(crate::sim::passes::shaders::surface().into()),
        });
        let textures_layout = textures_layout(device);
        let scene = target(device, "surface scene", COLOR_FORMAT, size);
        let distance = target(device, "surface distance", DISTANCE_FORMAT, size);
        // Half the resolution: thickness varies slowly, and the second splat of every sphere
        // costs a quarter of the pixels.
        let half = (size.0.div_ceil(2), size.1.div_ceil(2));
        let thickness = target(device, "surface thickness", thickness_format, half);
        let filtered = [
            target(device, "surface filtered x", DISTANCE_FORMAT, size),
            target(device, "surface filtered", DISTANCE_FORMAT, size),
        ];
        let direction = |d: [i32; 2]| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("surface filter direction"),
                contents: bytemuck::cast_slice(&[d[0], d[1], 0, 0]),
                usage: wgpu::BufferUsages::UNIFORM,
            })
        };
        let bind = |a: &wgpu::TextureView,
                    b: &wgpu::TextureView,
                    c: &wgpu::TextureView,
                    u: &wgpu::Buffer| {
            textures_bind_group(device, &textures_layout, [a, b, c], u)
        };
        let (along_x, along_y) = (direction([1, 0]), direction([0, 1]));
        let filter_x = bind(&distance.view, &thickness.view, &scene.view, &along_x);
        let filter_y = bind(&filtered[0].view, &thickness.view, &scene.view, &along_y);
        let shade = bind(&filtered[1].view, &thickness.view, &scene.view, &along_x);
        let layouts = [params_layout, &textures_layout];
        // The splats read no texture: their layout stops at the renderer's parameters.
        let splat = |label, vertex, fragment, format, blend, depth| {
            sphere_pipeline(
                device,
                &module,
                &layouts[..1],
                label,
                vertex,
                fragment,
                format,
                blend,
                depth,
            )
        };
        let additive = additive_blend(tinted);
        Self {
            depth_pipeline: splat(
                "surface depth",
                ImpostorVertex::Shape,
                "fs_depth",
                DISTANCE_FORMAT,
                None,
                DepthUse::TestedMarkingFluid,
            ),
            thickness_pipeline: splat(
                "surface thickness",
                thickness_vertex,
                thickness_fragment,
                thickness_format,
                Some(additive),
                DepthUse::None,
            ),
            filter_pipeline: fullscreen_pipeline(
                device,
                &module,
                &layouts,
                "fs_filter",
                DISTANCE_FORMAT,
            ),
            shade_pipeline: fullscreen_pipeline(
                device,
                &module,
                &layouts,
                shade_fragment,
                COLOR_FORMAT,
            ),
            scene: scene.view,
            scene_texture: scene.texture,
            distance,
            thickness,
            filtered,
            filter_x,
            filter_y,
            shade,
        }
    }

    /// The filtered view distance of the last frame, row by row (zero where no fluid): what the
    /// shading's normals are made from.
    pub fn filtered_depth(&self, ctx: &crate::gpu::GpuContext) -> crate::error::Result<Vec<f32>> {
        let bytes =
            crate::gpu::read_texture_rgba8(&ctx.device, &ctx.queue, &self.filtered[1].texture)?;
        Ok(bytemuck::pod_collect_to_vec(&bytes))
    }

    /// Records the fluid's passes after the scene behind it was drawn into `self.scene` with
    /// `depth` holding its depth (and a cleared stencil); the frame goes into `output`.
    pub fn record(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        params: &wgpu::BindGroup,
        depth: &wgpu::TextureView,
        particles: &wgpu::Buffer,
        count: u32,
        output: &wgpu::Texture,
    ) {
        let clear = wgpu::Color::TRANSPARENT;
        // The nearest sphere, depth-tested against the obstacles already in `depth`; the
        // stencil marks the pixels it covers.
        {
            let mut pass = begin(
                encoder,
                "surface depth",
                &self.distance.view,
                Some(clear),
                Some((depth, AttachedDepth::Written)),
            );
            pass.set_pipeline(&self.depth_pipeline);
            pass.set_bind_group(0, params, &[]);
            pass.set_stencil_reference(FLUID_STENCIL);
            pass.set_vertex_buffer(0, particles.slice(..));
            pass.draw(0..IMPOSTOR_VERTICES, 0..count);
        }
        {
            let mut pass = begin(
                encoder,
                "surface thickness",
                &self.thickness.view,
                Some(clear),
                None,
            );
            pass.set_pipeline(&self.thickness_pipeline);
            pass.set_bind_group(0, params, &[]);
            pass.set_vertex_buffer(0, particles.slice(..));
            pass.draw(0..IMPOSTOR_VERTICES, 0..count);
        }
        // The full-screen passes run on the fluid's pixels only; the rest keep their clear
        // (no fluid) or, in the frame, the scene behind.
        for (group, into) in [
            (&self.filter_x, &self.filtered[0]),
            (&self.filter_y, &self.filtered[1]),
        ] {
            let mut pass = begin(
                encoder,
                "surface filter",
                &into.view,
                Some(clear),
                Some((depth, AttachedDepth::ReadOnly)),
            );
            pass.set_pipeline(&self.filter_pipeline);
            pass.set_bind_group(0, params, &[]);
            pass.set_bind_group(1, group, &[]);
            pass.set_stencil_reference(FLUID_STENCIL);
            pass.draw(0..3, 0..1);
        }
        encoder.copy_texture_to_texture(
            self.scene_texture.as_image_copy(),
            output.as_image_copy(),
            output.size(),
        );
        let view = output.create_view(&Default::default());
        let mut pass = begin(
            encoder,
            "surface shade",
            &view,
            None,
            Some((depth, AttachedDepth::ReadOnly)),
        );
        pass.set_pipeline(&self.shade_pipeline);
        pass.set_bind_group(0, params, &[]);
        pass.set_bind_group(1, &self.shade, &[]);
        pass.set_stencil_reference(FLUID_STENCIL);
        pass.draw(0..3, 0..1);
    }
}

/// How a pass of the surface style holds the frame's depth-stencil target.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum AttachedDepth {
    /// Depth and stencil loaded and stored.
    Written,
    /// Read only: the stencil masks the pass.
    ReadOnly,
}

/// A render pass into `target` (cleared to `clear`, or loaded without one), with `depth`
/// attached as it says.
fn begin<'e>(
    encoder: &'e mut wgpu::CommandEncoder,
    label: &'static str,
    target: &wgpu::TextureView,
    clear: Option<wgpu::Color>,
    depth: Option<(&wgpu::TextureView, AttachedDepth)>,
) -> wgpu::RenderPass<'e> {
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view: target,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations {
                load: clear.map_or(wgpu::LoadOp::Load, wgpu::LoadOp::Clear),
                store: wgpu::StoreOp::Store,
            },
        })],
        depth_stencil_attachment: depth.map(|(view, held)| {
            let written = held == AttachedDepth::Written;
            wgpu::RenderPassDepthStencilAttachment {
                view,
                depth_ops: written.then_some(wgpu::Operations {
                    load: wgpu::LoadOp::Load,
                    store: wgpu::StoreOp::Store,
                }),
                stencil_ops: written.then_some(wgpu::Operations {
                    load: wgpu::LoadOp::Load,
                    store: wgpu::StoreOp::Store,
                }),
            }
        }),
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}

/// A full-screen pass of `fragment` into a target of `format`.
fn fullscreen_pipeline(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    layouts: &[&wgpu::BindGroupLayout],
    fragment: &'static str,
    format: wgpu::TextureFormat,
) -> wgpu::RenderPipeline {
    render_pipeline(
        device,
        module,
        layouts,
        PipelineSpec {
            label: fragment,
            vertex: "vs_fullscreen",
            fragment,
            buffer: None,
            topology: wgpu::PrimitiveTopology::TriangleList,
            format,
            blend: None,
            depth: DepthUse::FluidOnly,
        },
    )
}

/// The surface normal in view space at `pixel` of a filtered depth image: CPU twin of
/// `surface_normal` in shaders/render/surface.wgsl. None where the pixel has no fluid.
pub fn surface_normal(
    depth: &[f32],
    (width, height): (u32, u32),
    pixel: (i32, i32),
    projection: glam::Mat4,
) -> Option<glam::Vec3> {
    use glam::{Vec2, Vec3};
    let load = |x: i32, y: i32| {
        let (x, y) = (x.clamp(0, width as i32 - 1), y.clamp(0, height as i32 - 1));
        depth[(y as u32 * width + x as u32) as usize]
    };
    let view_point = |p: Vec2, z: f32| {
        let ndc = Vec2::new(
            2.0 * p.x / width as f32 - 1.0,
            1.0 - 2.0 * p.y / height as f32,
        );
        Vec3::new(
            ndc.x / projection.x_axis.x * z,
            ndc.y / projection.y_axis.y * z,
            -z,
        )
    };
    let z = load(pixel.0, pixel.1);
    if z <= 0.0 {
        return None;
    }
    let here = Vec2::new(pixel.0 as f32 + 0.5, pixel.1 as f32 + 0.5);
    let centre = view_point(here, z);
    let mut steps = [Vec3::X, Vec3::Y];
    for (axis, step) in steps.iter_mut().enumerate() {
        let offset = if axis == 0 { (1, 0) } else { (0, 1) };
        let za = load(pixel.0 + offset.0, pixel.1 + offset.1);
        let zb = load(pixel.0 - offset.0, pixel.1 - offset.1);
        let shift = Vec2::new(offset.0 as f32, offset.1 as f32);
        if za > 0.0 && (zb <= 0.0 || (za - z).abs() <= (zb - z).abs()) {
            *step = view_point(here + shift, za) - centre;
        } else if zb > 0.0 {
            *step = centre - view_point(here - shift, zb);
        }
    }
    let n = steps[0].cross(-steps[1]).normalize();
    Some(if n.z < 0.0 { -n } else { n })
}

/// Group 1 of the full-screen passes: three textures read unfiltered and the filter's
/// direction.
fn textures_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    let texture_entry = |binding| wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable: false },
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        },
        count: None,
    };
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("surface textures"),
        entries: &[
            texture_entry(0),
            texture_entry(1),
            texture_entry(2),
            wgpu::BindGroupLayoutEntry {
                binding: 3,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            },
        ],
    })
}

/// `textures` at bindings 0 to 2 and `direction` at 3, in `textures_layout`'s layout.
fn textures_bind_group(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    textures: [&wgpu::TextureView; 3],
    direction: &wgpu::Buffer,
) -> wgpu::BindGroup {
    let mut entries: Vec<wgpu::BindGroupEntry<'_>> = textures
        .iter()
        .enumerate()
        .map(|(binding, view)| wgpu::BindGroupEntry {
            binding: binding as u32,
            resource: wgpu::BindingResource::TextureView(view),
        })
        .collect();
    entries.push(wgpu::BindGroupEntry {
        binding: 3,
        resource: direction.as_entire_binding(),
    });
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("surface textures"),
        layout,
        entries: &entries,
    })
}

/// The thickness target's format and the splat's and shading's entry points: plain, or
/// carrying the colour_by colours.
fn thickness_style(
    tinted: bool,
) -> (
    wgpu::TextureFormat,
    ImpostorVertex,
    &'static str,
    &'static str,
) {
    if tinted {
        (
            TINTED_THICKNESS_FORMAT,
            ImpostorVertex::Coloured,
            "fs_thickness_tinted",
            "fs_shade_tinted",
        )
    } else {
        (
            THICKNESS_FORMAT,
            ImpostorVertex::Shape,
            "fs_thickness",
            "fs_shade",
        )
    }
}

/// Every channel summed: the tinted target keeps the colour's blue in alpha.
fn additive_blend(tinted: bool) -> wgpu::BlendState {
    let sum = wgpu::BlendComponent {
        src_factor: wgpu::BlendFactor::One,
        dst_factor: wgpu::BlendFactor::One,
        operation: wgpu::BlendOperation::Add,
    };
    wgpu::BlendState {
        color: sum,
        alpha: if tinted {
            sum
        } else {
            wgpu::BlendComponent::REPLACE
        },
    }
}
